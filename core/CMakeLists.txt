add_library(nefsim_core
  src/format.cpp
  src/memory.cpp
  src/rng.cpp
  src/distributions.cpp
  src/neuron_types.cpp
  src/lif_kernels.cpp
  src/membrane_lif.cpp
  src/adaptive_lif.cpp
  src/saturating_rates.cpp
  src/rates_to_spikes.cpp
  src/izhikevich.cpp
  src/synapse.cpp
  src/learning_rule.cpp
  src/solvers.cpp
  src/decoder_solve.cpp
  src/dense_kernels.cpp
  src/node_model.cpp
  src/processes.cpp
  src/value_function.cpp
  src/expression.cpp
  src/parameters.cpp
  src/node_model_registry.cpp
  src/node_model_docs.cpp
)
target_include_directories(nefsim_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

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
# muparser (Debian's libmuparser-dev) compiles the expressions of src/expression.cpp; its headers
# stay private, and the static library is linked by path, as SLEEF is.
find_path(NEFSIM_MUPARSER_INCLUDE muParser.h REQUIRED)
find_library(NEFSIM_MUPARSER muparser REQUIRED)
target_include_directories(nefsim_core PRIVATE ${NEFSIM_MUPARSER_INCLUDE})
target_link_libraries(nefsim_core PUBLIC Eigen3::Eigen PRIVATE ${NEFSIM_SLEEF} ${NEFSIM_MUPARSER} ${CMAKE_DL_LIBS})
nefsim_precompile(nefsim_core)
# Usage requirements that programs built against the library must share with it. Eigen aligns
# heap blocks to what the instruction set wants (32 bytes with -march=x86-64-v3, through its own
# malloc wrapper; 16 without AVX, plain malloc), so a program built with default flags that
# frees a matrix the library allocated, or the reverse, would corrupt the heap. Fixing the
# heap and the static (fixed-size member) alignment at 32 makes every translation unit, the
# library's and its users', allocate and lay out Eigen objects alike; an x86-64-v3 build
# already uses 32.
target_compile_definitions(nefsim_core PUBLIC EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32)
# The headers use C++20 (std::span).
target_compile_features(nefsim_core PUBLIC cxx_std_20)
