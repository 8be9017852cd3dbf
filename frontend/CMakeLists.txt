add_library(nefsim_frontend
  src/network.cpp
  src/graph.cpp
  src/builder.cpp
  src/model_file.cpp
  src/model_values.cpp
  src/yaml_values.cpp
  src/overrides.cpp
  src/decoder_store.cpp
  src/node_params.cpp
)
target_include_directories(nefsim_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(nefsim_frontend PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(nefsim_frontend PUBLIC nefsim_core nefsim_models PRIVATE yaml-cpp)

add_executable(nefsim
  cli/main.cpp
  cli/run_command.cpp
  cli/outputs.cpp
  cli/resources.cpp
  cli/allocation_meter.cpp
  cli/control_report.cpp
  cli/figure_data.cpp
  cli/models_command.cpp
  cli/map_command.cpp
  cli/sweep_spec.cpp
  cli/sweep_runner.cpp
  cli/sweep_outputs.cpp
  cli/sweep_command.cpp
)
target_include_directories(nefsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(nefsim PRIVATE nefsim_frontend nefsim_backends Boost::program_options yaml-cpp)
target_compile_definitions(nefsim PRIVATE NEFSIM_VERSION="${PROJECT_VERSION}")
nefsim_precompile(nefsim_frontend)
