add_library(nefsim_core
  src/format.cpp
  src/memory.cpp
  src/rng.cpp
  src/distributions.cpp
  src/neuron_types.cpp
  src/lif_kernels.cpp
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

# The LIF step's vector kernels (src/lif_kernels.hpp), one file per instruction set, each built
# for its own and chosen at run time from what the CPU has; they use SLEEF (Debian's
# libsleef-dev) for vector log1p and expm1 whose bits do not depend on the vector width.
find_path(NEFSIM_SLEEF_INCLUDE sleef.h REQUIRED)
find_library(NEFSIM_SLEEF sleef REQUIRED)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(nefsim_core PRIVATE src/lif_kernels_avx2.cpp src/lif_kernels_avx512.cpp)
  set_source_files_properties(src/lif_kernels_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma" SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(src/lif_kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx2;-mfma" SKIP_PRECOMPILE_HEADERS ON)
  set_source_files_properties(src/lif_kernels.cpp PROPERTIES COMPILE_DEFINITIONS NEFSIM_X86_KERNELS=1)
endif()
target_include_directories(nefsim_core PRIVATE ${NEFSIM_SLEEF_INCLUDE})
# OpenBLAS (Debian's libopenblas-dev) for the decoder solve's Gram update and Cholesky, loaded
# with dlopen at its first use (src/dense_kernels.cpp says why); the library it loads is found
# here, so that a missing package fails the configure step, not the first solve.
find_library(NEFSIM_OPENBLAS NAMES libopenblas.so.0 REQUIRED)
target_link_libraries(nefsim_core PUBLIC Eigen3::Eigen PRIVATE ${NEFSIM_SLEEF} ${CMAKE_DL_LIBS})
nefsim_precompile(nefsim_core)
