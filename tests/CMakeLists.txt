find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(nefsim_tests
  unit/allocation_counter.cpp
  unit/test_rng_distributions.cpp
  unit/test_neuron_types.cpp
  unit/test_adaptive_lif.cpp
  unit/test_synapse.cpp
  unit/test_node_models.cpp
  unit/test_solvers.cpp
  unit/test_model_file.cpp
  unit/test_builder.cpp
  unit/test_reference_simulator.cpp
  unit/test_cli.cpp
  unit/test_cart_pendulum.cpp
  unit/test_lqr.cpp
  unit/test_control_metrics.cpp
  unit/test_pid.cpp
  unit/test_sliding_mode.cpp
  unit/test_mpc.cpp
  unit/test_control_models.cpp
  unit/test_param_defaults.cpp
  unit/test_loihi_backend.cpp
  unit/test_loihi_discretize.cpp
  unit/test_loihi_emulator.cpp
  unit/test_loihi_mapping.cpp
  unit/test_learning.cpp
  unit/test_sweep.cpp
  unit/test_sweep_tables.cpp
  unit/test_few_neuron.cpp
  unit/test_run_api.cpp
  unit/test_limits.cpp
  unit/test_decoder_cache.cpp
  unit/test_fuzz_regressions.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/entries.cpp
)
target_link_libraries(nefsim_tests PRIVATE nefsim_run yaml-cpp GTest::gtest_main)
# The Loihi backend's private headers (loihi/discretize.hpp, ...), for its unit tests.
target_include_directories(nefsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/backends)
# And core's (lif_kernels.hpp), so that every LIF kernel the CPU runs is tested, not only the one
# in use.
target_include_directories(nefsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# And the frontend's (decoder_store.hpp), for the decoder cache's tests, and the fuzz targets'
# entry functions (fuzz/entries.hpp), which replay the inputs the fuzzers found.
target_include_directories(nefsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/frontend/src ${PROJECT_SOURCE_DIR}/fuzz)
# And the run API's (sweep_tables.hpp), for the sweep tables' own tests.
target_include_directories(nefsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/run/src)
# And the C++ examples' flagship network (examples/cpp/flagship.hpp), which the run API's tests
# compare with the model file.
target_include_directories(nefsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/cpp)
target_compile_definitions(nefsim_tests PRIVATE
  NEFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NEFSIM_CLI="$<TARGET_FILE:nefsim>")
add_dependencies(nefsim_tests nefsim)
nefsim_precompile(nefsim_tests <gtest/gtest.h>)
# The tests' own code at -O1 (the libraries they test keep the build's optimisation): it
# compiles in about two thirds of the time and the suite still runs in seconds.
target_compile_options(nefsim_tests PRIVATE -O1)
gtest_discover_tests(nefsim_tests DISCOVERY_TIMEOUT 60)

# nefsim plot's Python package (frontend/plot/nefsim_plot), with Debian's interpreter, which has
# python3-matplotlib (dev.sh installs it); the tests make real run and sweep folders with the
# nefsim executable.
add_test(NAME Plot.PythonPackage
  COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/plot -t ${PROJECT_SOURCE_DIR}/tests/plot)
set_tests_properties(Plot.PythonPackage PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/share/nefsim/python;NEFSIM_CLI=$<TARGET_FILE:nefsim>;MPLBACKEND=Agg"
  TIMEOUT 300)

# The installed CMake package and the C++ examples built against it (examples/cpp). Not in a
# sanitizer build: its libraries need the sanitizer runtime, which the package does not export.
if(NOT NEFSIM_SANITIZE)
  add_test(NAME Package.InstalledExamples
    COMMAND ${PROJECT_SOURCE_DIR}/tests/package/check_installed_package.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Package.InstalledExamples PROPERTIES LABELS integration TIMEOUT 600)
endif()

# Every public header compiles on its own (a program may include any one first).
add_test(NAME Package.HeadersCompileAlone
  COMMAND ${PROJECT_SOURCE_DIR}/tests/package/headers_compile_alone.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR})
set_tests_properties(Package.HeadersCompileAlone PROPERTIES LABELS integration TIMEOUT 600)
