// The inputs of the bugs the fuzzers found (fuzz/regressions/<target>/), each fed to the entry
// function its fuzz target calls (fuzz/entries.hpp): every one must be refused with a
// nefsim::Error or accepted, never crash, hang or throw anything else. The sanitizer build
// (./dev.sh test-sanitize) replays them under ASan and UBSan as the fuzzers ran them.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "entries.hpp"
#include "test_files.hpp"

namespace nefsim::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> regressions(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(NEFSIM_SOURCE_DIR) / "fuzz" / "regressions" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  return files;
}

void replay(const std::string& target, void (*entry)(std::string_view)) {
  for (const fs::path& file : regressions(target)) {
    SCOPED_TRACE(file.string());
    const std::string input = nefsim::test::read_file(file);
    try {
      entry(input);
    } catch (const Error&) {
    }
  }
}

TEST(FuzzRegressions, ModelFile) { replay("model_file", model_file); }
TEST(FuzzRegressions, SweepSpec) { replay("sweep_spec", sweep_spec); }
TEST(FuzzRegressions, ChipProfile) { replay("chip_profile", chip_profile); }
TEST(FuzzRegressions, DecoderCache) { replay("decoder_cache", decoder_cache); }

}  // namespace
}  // namespace nefsim::fuzz
