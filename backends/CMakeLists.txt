add_library(nefsim_backends
  src/registry.cpp
  reference/reference_simulator.cpp
  loihi/chip_profile.cpp
  loihi/loihi_rates.cpp
  loihi/lower.cpp
  loihi/split.cpp
  loihi/validate.cpp
  loihi/discretize.cpp
  loihi/allocate.cpp
  loihi/mapping.cpp
  loihi/routes.cpp
  loihi/learning.cpp
  loihi/emulator.cpp
  loihi/energy.cpp
  loihi/loihi_simulator.cpp
  loihi/map_report.cpp
)
target_include_directories(nefsim_backends PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nefsim_backends PUBLIC nefsim_core PRIVATE yaml-cpp)
nefsim_precompile(nefsim_backends)
