#include "entries.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "decoder_store.hpp"
#include "loihi/chip_profile.hpp"
#include "nefsim/frontend/overrides.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/sweep_spec.hpp"

namespace nefsim::fuzz {
namespace {

namespace fs = std::filesystem;

// A folder of this process's own for the readers that take a path, on tmpfs when there is one
// (a fuzzer writes a file per input), removed at exit.
class Scratch {
 public:
  Scratch() {
    const fs::path base =
        fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir_ = base / ("nefsim-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // `bytes` as the file `name` in the folder; its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    std::string path = (dir_ / name).string();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0)
      throw std::runtime_error("fuzz: cannot write " + path);
    return path;
  }

 private:
  fs::path dir_;
};

const Scratch& scratch() {
  static const Scratch s;
  return s;
}

std::vector<frontend::Override> override_lines(std::string_view text) {
  constexpr std::string_view kPrefix = "#set ";
  std::vector<frontend::Override> overrides;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(0, end);
    if (line.starts_with(kPrefix))
      overrides.push_back(frontend::parse_override(std::string(line.substr(kPrefix.size()))));
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return overrides;
}

}  // namespace

void model_file(std::string_view input) {
  const std::string text(input);
  nefsim::parse_model_text(text, "fuzz.yaml", override_lines(text));
}

void sweep_spec(std::string_view input) {
  const SweepSpec spec = load_sweep_spec(scratch().write("spec.yaml", input));
  sweep_json(spec);
}

void chip_profile(std::string_view input) {
  loihi::load_chip_profile(scratch().write("chip.yaml", input));
}

void decoder_cache(std::string_view input) {
  if (input.size() < 2) return;
  const auto rows = 1 + static_cast<unsigned char>(input[0]) % 4,
             cols = 1 + static_cast<unsigned char>(input[1]) % 8;
  const frontend::decoder_entry::Identity identity{kDecoderCacheIdentity[0],
                                                   kDecoderCacheIdentity[1]};
  frontend::decoder_entry::decode(input.substr(2), "fuzz.decoders", rows, cols, identity);
}

}  // namespace nefsim::fuzz
