#include "self_executable.hpp"

#include <filesystem>

#include "nefsim/core/errors.hpp"

namespace nefsim::cli {

std::string self_executable(const std::string& command) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw Error(command + ": cannot find the nefsim executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace nefsim::cli
