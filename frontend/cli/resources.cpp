#include "resources.hpp"

#include <sys/resource.h>

#include <filesystem>

#include "nefsim/core/errors.hpp"

namespace nefsim::cli {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

std::string self_executable(const std::string& command) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error(command + ": cannot find the nefsim executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace nefsim::cli
