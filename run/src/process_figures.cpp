#include "process_figures.hpp"

#include <sys/resource.h>

#include <cstddef>

// A heap meter linked into the program defines these (the nefsim executable's interposes
// malloc). They are weak here so that a program without one links, and reports no figure,
// rather than every program that uses the library having its malloc replaced.
extern "C" {
__attribute__((weak)) std::size_t nefsim_heap_meter_peak_bytes();
__attribute__((weak)) const char* nefsim_heap_meter_method();
}

namespace nefsim::detail {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto s = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

std::optional<double> peak_heap_mib() {
  if (!nefsim_heap_meter_peak_bytes) return std::nullopt;
  return static_cast<double>(nefsim_heap_meter_peak_bytes()) / (1024.0 * 1024.0);
}

std::string heap_meter_method() {
  return nefsim_heap_meter_method ? nefsim_heap_meter_method()
                                  : "not measured (this program links no heap meter)";
}

}  // namespace nefsim::detail
