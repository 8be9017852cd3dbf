add_library(nefsim_core
  src/format.cpp
  src/memory.cpp
  src/rng.cpp
  src/distributions.cpp
  src/neuron_types.cpp
  src/membrane_lif.cpp
  src/synapse.cpp
  src/learning_rule.cpp
  src/solvers.cpp
  src/decoder_solve.cpp
  src/dense_kernels.cpp
  src/node_model.cpp
  src/value_function.cpp
  src/parameters.cpp
)
target_include_directories(nefsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenBLAS (Debian's libopenblas-dev) for the decoder solve's Gram update and Cholesky.
find_library(NEFSIM_OPENBLAS openblas REQUIRED)
target_link_libraries(nefsim_core PUBLIC Eigen3::Eigen PRIVATE ${NEFSIM_OPENBLAS})
nefsim_precompile(nefsim_core)
