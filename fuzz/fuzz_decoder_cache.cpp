// libFuzzer target: decoder cache entries (nefsim::fuzz::decoder_cache in entries.hpp).

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nefsim::fuzz::run(nefsim::fuzz::decoder_cache, data, size);
}
