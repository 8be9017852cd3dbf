add_library(nefsim_backends
  src/registry.cpp
  reference/reference_simulator.cpp
)
target_include_directories(nefsim_backends PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nefsim_backends PUBLIC nefsim_core)
