// libFuzzer target: chip profiles (nefsim::fuzz::chip_profile in entries.hpp).

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nefsim::fuzz::run(nefsim::fuzz::chip_profile, data, size);
}
