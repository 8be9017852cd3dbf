# The run API (include/nefsim/run): what the nefsim command line, C++ programs and the Python
# package call. It is the one layer that knows frontend, backends and models together.
add_library(nefsim_run
  src/load.cpp
  src/simulation.cpp
  src/run_report.cpp
  src/control_metrics.cpp
  src/figure_data.cpp
  src/process_figures.cpp
  src/json_text.cpp
  src/report_json.cpp
  src/run_folder.cpp
  src/map.cpp
  src/sweep_spec.cpp
  src/sweep_runner.cpp
  src/sweep_state.cpp
  src/sweep_tables.cpp
  src/sweep.cpp
)
target_include_directories(nefsim_run PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# nlohmann-json is header-only, so it stays out of the installed package's link interface.
target_link_libraries(nefsim_run PUBLIC nefsim_frontend nefsim_backends nefsim_models
                                 PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
nefsim_precompile(nefsim_run)
