find_package(GTest REQUIRED)
include(GoogleTest)

# Two executables, one per CTest label, so that `ctest -L unit` (./dev.sh test-fast) runs the
# fast half alone: unit/ tests the libraries in-process, one piece at a time; integration/ runs
# the nefsim executable (the CLI and sweep tests) and every example for its whole duration.
add_executable(nefsim_unit_tests
  unit/allocation_counter.cpp
  unit/test_rng_distributions.cpp
  unit/test_neuron_types.cpp
  unit/test_adaptive_lif.cpp
  unit/test_saturating_rates.cpp
  unit/test_rates_to_spikes.cpp
  unit/test_izhikevich.cpp
  unit/test_synapse.cpp
  unit/test_node_models.cpp
  unit/test_processes.cpp
  unit/test_sampled_signal.cpp
  unit/test_solvers.cpp
  unit/test_model_file.cpp
  unit/test_subnetworks.cpp
  unit/test_yaml_values.cpp
  unit/test_expressions.cpp
  unit/test_builder.cpp
  unit/test_random_sparse.cpp
  unit/test_reference_simulator.cpp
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
  unit/test_learning_rules.cpp
  unit/test_sweep_tables.cpp
  unit/test_few_neuron.cpp
  unit/test_run_api.cpp
  unit/test_limits.cpp
  unit/test_decoder_cache.cpp
  unit/test_fuzz_regressions.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/entries.cpp
)
add_executable(nefsim_integration_tests
  integration/test_cli.cpp
  integration/test_sweep.cpp
  integration/test_examples.cpp
  integration/test_cuba.cpp
)
foreach(t nefsim_unit_tests nefsim_integration_tests)
  target_link_libraries(${t} PRIVATE nefsim_run yaml-cpp GTest::gtest_main)
  # The helpers both halves use (cli_runner.hpp, model_runs.hpp, test_files.hpp) are in unit/.
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(${t} PRIVATE
    NEFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NEFSIM_CLI="$<TARGET_FILE:nefsim>")
  # The tests' own code at -O1 (the libraries they test keep the build's optimisation): it
  # compiles in about two thirds of the time and the suite still runs in seconds.
  target_compile_options(${t} PRIVATE -O1)
endforeach()
# The integration tests run the executable; a few unit tests do too (nefsim map --json, a run
# under a memory limit), so both depend on it.
add_dependencies(nefsim_unit_tests nefsim)
add_dependencies(nefsim_integration_tests nefsim)
# The Loihi backend's private headers (loihi/discretize.hpp, ...), for its unit tests.
target_include_directories(nefsim_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/backends)
# And core's (lif_kernels.hpp), so that every LIF kernel the CPU runs is tested, not only the one
# in use.
target_include_directories(nefsim_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# And the frontend's (decoder_store.hpp), for the decoder cache's tests, and the fuzz targets'
# entry functions (fuzz/entries.hpp), which replay the inputs the fuzzers found.
target_include_directories(nefsim_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/frontend/src ${PROJECT_SOURCE_DIR}/fuzz)
# And the run API's (sweep_tables.hpp), for the sweep tables' own tests.
target_include_directories(nefsim_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/run/src)
# And the C++ examples' flagship network (examples/cpp/flagship.hpp), which the run API's tests
# compare with the model file.
target_include_directories(nefsim_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/cpp)
nefsim_precompile(nefsim_unit_tests <gtest/gtest.h>)
# The same precompiled header: the two have the same flags.
if(NEFSIM_PCH)
  target_precompile_headers(nefsim_integration_tests REUSE_FROM nefsim_unit_tests)
endif()
gtest_discover_tests(nefsim_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
gtest_discover_tests(nefsim_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)

# nefsim plot's Python package (frontend/plot/nefsim_plot), with Debian's interpreter, which has
# python3-matplotlib (dev.sh installs it); the tests make real run and sweep folders with the
# nefsim executable.
add_test(NAME Plot.PythonPackage
  COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/tests/plot -t ${PROJECT_SOURCE_DIR}/tests/plot)
set_tests_properties(Plot.PythonPackage PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/share/nefsim/python;NEFSIM_CLI=$<TARGET_FILE:nefsim>;MPLBACKEND=Agg"
  LABELS integration TIMEOUT 300)

# The Python package (frontend/python): its own tests, under Debian's pytest (dev.sh installs
# python3-pytest), against the build tree's package and nefsim executable.
if(NEFSIM_BUILD_PYTHON)
  # Nengo, where ../shared/third_party has it, for the Nengo backend's comparisons with
  # nengo.Simulator (test_nengo_backend.py skips itself without it).
  set(NEFSIM_TEST_PYTHONPATH ${CMAKE_BINARY_DIR}/python)
  get_filename_component(NEFSIM_NENGO_SOURCE ${PROJECT_SOURCE_DIR}/../shared/third_party/nengo ABSOLUTE)
  if(EXISTS ${NEFSIM_NENGO_SOURCE}/nengo)
    string(APPEND NEFSIM_TEST_PYTHONPATH ":${NEFSIM_NENGO_SOURCE}")
  endif()
  add_test(NAME Python.Package
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(Python.Package PROPERTIES
    ENVIRONMENT "PYTHONPATH=${NEFSIM_TEST_PYTHONPATH};NEFSIM_CLI=$<TARGET_FILE:nefsim>"
    LABELS integration TIMEOUT 600)
endif()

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
