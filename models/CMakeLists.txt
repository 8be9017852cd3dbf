add_library(nefsim_models
  src/plant.cpp
  src/cart_pendulum.cpp
  src/lqr.cpp
  src/lqr_controller.cpp
  src/control_metrics.cpp
  src/pid.cpp
  src/sliding_mode.cpp
  src/mpc.cpp
  src/gate.cpp
  src/sampled_signal.cpp
  src/spike_encoder.cpp
  src/devices/lui_board.cpp
  src/node_model_types.cpp
)
target_include_directories(nefsim_models PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(nefsim_models PUBLIC nefsim_core)
nefsim_precompile(nefsim_models)
