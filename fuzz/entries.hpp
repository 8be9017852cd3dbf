#pragma once
// The fuzz targets' entry functions, one per reader of untrusted input. The libFuzzer
// programs (fuzz_<name>.cpp) and the regression tests (tests/unit/test_fuzz_regressions.cpp)
// both call these, so a saved crash input replays exactly. Each returns on an input it
// accepts and throws nefsim::Error on one it refuses; anything else (another exception, a
// crash, a sanitizer report, a hang) is a bug.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "nefsim/core/errors.hpp"

namespace nefsim::fuzz {

/// A model file with overrides: the input is the YAML text, and each of its lines that starts
/// with "#set " (a YAML comment) is also a `--set KEY.PATH=VALUE` applied to it.
void model_file(std::string_view input);

/// A sweep spec, written to a file and read by load_sweep_spec, then described as sweep.json.
void sweep_spec(std::string_view input);

/// A chip profile file (backends/loihi/profiles/*.yaml), read by load_chip_profile.
void chip_profile(std::string_view input);

/// A decoder cache entry: the first two bytes choose the problem's decoders' shape (1-4 rows,
/// 1-8 columns), the rest is the entry, decoded as written by a build of identity
/// kDecoderCacheIdentity (which the seed entries carry).
void decoder_cache(std::string_view input);

inline constexpr unsigned long long kDecoderCacheIdentity[2] = {0x6e656673696d4643ull,
                                                                0x66757a7a2d736565ull};

/// LLVMFuzzerTestOneInput's body: a refusal is an ordinary outcome; any other exception
/// escapes, and libFuzzer reports it as a crash.
inline int run(void (*entry)(std::string_view), const std::uint8_t* data, std::size_t size) {
  try {
    entry({reinterpret_cast<const char*>(data), size});
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace nefsim::fuzz
