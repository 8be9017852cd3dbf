#pragma once
// A whole file as text, for the tests that read what the CLI wrote or what examples/ ships.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace nefsim::test {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace nefsim::test
