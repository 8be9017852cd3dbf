# Benchmarks (Google Benchmark). Run them with bench/run_benchmarks.sh, which builds Release,
# takes medians over repetitions and checks each figure against its floor (bench/README.md).
find_package(benchmark REQUIRED)

add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE nefsim_run benchmark::benchmark)
# The model files the benchmarks load (examples/communication_channel.yaml).
target_compile_definitions(bench_engine PRIVATE NEFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE nefsim_run benchmark::benchmark)
target_compile_definitions(bench_control PRIVATE NEFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The soak (bench/run_soak.sh): an hour simulated of the flagship, RSS read after each chunk.
add_executable(soak_run soak_run.cpp)
target_link_libraries(soak_run PRIVATE nefsim_run)
target_compile_definitions(soak_run PRIVATE NEFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
