add_library(nefsim_frontend
  src/network.cpp
  src/subnetworks.cpp
  src/graph.cpp
  src/builder.cpp
  src/build/context.cpp
  src/build/sizes.cpp
  src/build/ensemble.cpp
  src/build/node.cpp
  src/build/noise.cpp
  src/build/transform.cpp
  src/build/random_sparse.cpp
  src/build/decoded.cpp
  src/build/direct.cpp
  src/build/learning.cpp
  src/build/connection.cpp
  src/build/probe.cpp
  src/build/metric.cpp
  src/model_file.cpp
  src/model_values.cpp
  src/expression_values.cpp
  src/process_values.cpp
  src/yaml_values.cpp
  src/overrides.cpp
  src/decoder_store.cpp
  src/node_params.cpp
)
target_include_directories(nefsim_frontend PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(nefsim_frontend PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${Boost_INCLUDE_DIRS})
target_link_libraries(nefsim_frontend PUBLIC nefsim_core PRIVATE yaml-cpp)

add_executable(nefsim
  cli/main.cpp
  cli/run_command.cpp
  cli/self_executable.cpp
  cli/allocation_meter.cpp
  cli/models_command.cpp
  cli/map_command.cpp
  cli/sweep_command.cpp
  cli/plot_command.cpp
)
target_include_directories(nefsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(nefsim PRIVATE nefsim_run Boost::program_options)
target_compile_definitions(nefsim PRIVATE NEFSIM_VERSION="${PROJECT_VERSION}")
nefsim_precompile(nefsim_frontend)

# The figures' Python package (nefsim plot), copied beside the executable as it will be
# installed: <prefix>/bin/nefsim and <prefix>/share/nefsim/python/nefsim_plot.
set(NEFSIM_PLOT_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/plot/nefsim_plot)
file(GLOB NEFSIM_PLOT_FILES CONFIGURE_DEPENDS ${NEFSIM_PLOT_SOURCE}/*.py)
set(NEFSIM_PLOT_STAMP ${CMAKE_BINARY_DIR}/share/nefsim/python/nefsim_plot.stamp)
add_custom_command(OUTPUT ${NEFSIM_PLOT_STAMP}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_BINARY_DIR}/share/nefsim/python/nefsim_plot
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${NEFSIM_PLOT_SOURCE} ${CMAKE_BINARY_DIR}/share/nefsim/python/nefsim_plot
  COMMAND ${CMAKE_COMMAND} -E touch ${NEFSIM_PLOT_STAMP}
  DEPENDS ${NEFSIM_PLOT_FILES}
  COMMENT "Copying the nefsim_plot package")
add_custom_target(nefsim_plot ALL DEPENDS ${NEFSIM_PLOT_STAMP})
add_dependencies(nefsim nefsim_plot)
install(TARGETS nefsim RUNTIME DESTINATION bin)
install(DIRECTORY ${NEFSIM_PLOT_SOURCE} DESTINATION share/nefsim/python PATTERN __pycache__ EXCLUDE)
