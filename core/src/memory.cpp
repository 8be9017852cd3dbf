#include "nefsim/core/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "nefsim/core/errors.hpp"

namespace nefsim {
namespace {

// A limit file's number ("max" and absurd values mean none).
double read_limit(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return 0;
  try {
    const double v = std::stod(text);
    return v > 0 && v < 1e18 ? v : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

// The cgroup's memory limit: v2's memory.max or v1's memory.limit_in_bytes, at the process's
// own cgroup path and, inside a container whose cgroup namespace hides it, at the root.
double cgroup_limit() {
  std::ifstream in("/proc/self/cgroup");
  std::string line, v1, v2;
  while (std::getline(in, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1),
                      path = line.substr(second + 1);
    if (controllers.empty()) v2 = path;
    if (("," + controllers + ",").find(",memory,") != std::string::npos) v1 = path;
  }
  double best = 0;
  const auto take = [&](const std::string& file) {
    const double v = read_limit(file);
    if (v > 0 && (best == 0 || v < best)) best = v;
  };
  if (!v2.empty()) take("/sys/fs/cgroup" + v2 + "/memory.max");
  take("/sys/fs/cgroup/memory.max");
  if (!v1.empty()) take("/sys/fs/cgroup/memory" + v1 + "/memory.limit_in_bytes");
  take("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  return best;
}

double rlimit_bytes(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0;
  return static_cast<double>(r.rlim_cur);
}

}  // namespace

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

MemoryLimit memory_limit() {
  // Read once: the limits do not change while a model builds, and a large model asks often.
  static const MemoryLimit limit = [] {
    MemoryLimit l{physical_memory_bytes(), "physical memory"};
    const auto tighter = [&](double bytes, const char* what) {
      if (bytes > 0 && (l.bytes <= 0 || bytes < l.bytes)) l = {bytes, what};
    };
    tighter(rlimit_bytes(RLIMIT_AS), "ulimit -v");
    tighter(rlimit_bytes(RLIMIT_DATA), "ulimit -d");
    tighter(cgroup_limit(), "the cgroup's memory limit");
    return l;
  }();
  return limit;
}

void require_memory(double bytes, const std::string& what) {
  const MemoryLimit limit = memory_limit();
  if (limit.bytes <= 0 || bytes <= 0.8 * limit.bytes) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                " needs at least %.1f GiB, more than the %.1f GiB this process may use (%s)",
                bytes / (1 << 30), limit.bytes / (1 << 30), limit.what.c_str());
  throw Error(what + buf);
}

}  // namespace nefsim
