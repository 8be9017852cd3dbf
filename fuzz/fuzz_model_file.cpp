// libFuzzer target: model files with --set overrides (nefsim::fuzz::model_file in entries.hpp).

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nefsim::fuzz::run(nefsim::fuzz::model_file, data, size);
}
