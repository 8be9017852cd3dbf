#include "nefsim/core/memory.hpp"

#include <cstdio>

#include <unistd.h>

#include "nefsim/core/errors.hpp"

namespace nefsim {

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

void require_memory(double bytes, const std::string& what) {
  const double have = physical_memory_bytes();
  if (have <= 0 || bytes <= 0.8 * have) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, " needs at least %.1f GiB, more than this machine's %.1f GiB", bytes / (1 << 30),
                have / (1 << 30));
  throw Error(what + buf);
}

}  // namespace nefsim
