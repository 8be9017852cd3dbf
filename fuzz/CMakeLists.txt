# libFuzzer targets for the readers of untrusted input (entries.hpp): model files with
# overrides, sweep specs, chip profiles and decoder cache entries. `./dev.sh fuzz` builds them
# into build-fuzz/ with clang++ under ASan and UBSan (NEFSIM_SANITIZE) and runs each over its
# corpus (build-fuzz/corpus/<target>, seeded by the fuzz_corpus target) and the inputs of the
# bugs it found (regressions/<target>, which tests/unit/test_fuzz_regressions.cpp replays).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NEFSIM_FUZZ needs clang++ for libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++ (./dev.sh fuzz does)")
endif()
if(NOT NEFSIM_SANITIZE MATCHES "address" OR NOT NEFSIM_SANITIZE MATCHES "undefined")
  message(FATAL_ERROR "NEFSIM_FUZZ needs -DNEFSIM_SANITIZE=address,undefined, so that the libraries are checked as they are fuzzed")
endif()

# Coverage feedback from the libraries under test, not only from the targets' own code.
foreach(lib nefsim_core nefsim_models nefsim_frontend nefsim_backends nefsim_run)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# The entry functions; decoder_store.hpp and loihi/chip_profile.hpp are private headers.
add_library(nefsim_fuzz_entries STATIC entries.cpp)
target_include_directories(nefsim_fuzz_entries
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/frontend/src
  PRIVATE ${PROJECT_SOURCE_DIR}/backends)
target_link_libraries(nefsim_fuzz_entries PUBLIC nefsim_run)
target_compile_options(nefsim_fuzz_entries PRIVATE -fsanitize=fuzzer-no-link)

set(NEFSIM_FUZZ_TARGETS model_file sweep_spec chip_profile decoder_cache)
foreach(t ${NEFSIM_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE nefsim_fuzz_entries)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_decoder_cache_seeds make_decoder_cache_seeds.cpp)
target_link_libraries(make_decoder_cache_seeds PRIVATE nefsim_fuzz_entries)

# The seed corpora: the shipped model files and sweep specs (either reader gets both: each
# must refuse the other kind cleanly), a model with overrides, the chip profiles and
# generated cache entries. Copied over the corpus, which keeps what earlier runs added.
file(GLOB_RECURSE NEFSIM_FUZZ_YAML CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.yaml)
file(GLOB NEFSIM_FUZZ_OVERRIDE_SEEDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/model_file/*)
file(GLOB NEFSIM_FUZZ_PROFILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/backends/loihi/profiles/*.yaml)
set(corpus ${CMAKE_BINARY_DIR}/corpus)
add_custom_target(fuzz_corpus
  COMMAND ${CMAKE_COMMAND} -E make_directory ${corpus}/model_file ${corpus}/sweep_spec ${corpus}/chip_profile
          ${corpus}/decoder_cache ${CMAKE_BINARY_DIR}/artifacts
  COMMAND ${CMAKE_COMMAND} -E copy ${NEFSIM_FUZZ_YAML} ${NEFSIM_FUZZ_OVERRIDE_SEEDS} ${corpus}/model_file
  COMMAND ${CMAKE_COMMAND} -E copy ${NEFSIM_FUZZ_YAML} ${corpus}/sweep_spec
  COMMAND ${CMAKE_COMMAND} -E copy ${NEFSIM_FUZZ_PROFILES} ${corpus}/chip_profile
  COMMAND make_decoder_cache_seeds ${corpus}/decoder_cache
  COMMENT "Seeding the fuzz corpora in ${corpus}")

add_custom_target(fuzz_all DEPENDS fuzz_corpus)
foreach(t ${NEFSIM_FUZZ_TARGETS})
  add_dependencies(fuzz_all fuzz_${t})
endforeach()
