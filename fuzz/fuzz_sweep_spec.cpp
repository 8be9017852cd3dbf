// libFuzzer target: sweep specs (nefsim::fuzz::sweep_spec in entries.hpp).

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nefsim::fuzz::run(nefsim::fuzz::sweep_spec, data, size);
}
