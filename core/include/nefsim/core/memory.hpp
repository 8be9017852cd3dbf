#pragma once
// Refusing work that cannot fit in memory before it is attempted: with Linux's overcommit a
// too-large allocation often "succeeds" and the process is killed later, without a message.
// The limit is what this process may really use: the smallest of physical memory, its address
// space and data limits (ulimit -v, ulimit -d) and its cgroup's memory limit (memory.max, or
// memory.limit_in_bytes under cgroup v1), so a container or a batch job's limit counts.

#include <string>

namespace nefsim {

/// This machine's physical memory in bytes (0 when it cannot be read).
double physical_memory_bytes();

struct MemoryLimit {
  double bytes = 0;  // 0: unknown
  std::string what;  // "physical memory", "ulimit -v", "the cgroup's memory.max", ...
};
/// The tightest limit on this process's memory.
MemoryLimit memory_limit();

/// Throws nefsim::Error("<what> needs at least X GiB, more than the Y GiB this process may use
/// (<limit>)") when `bytes` exceeds 80% of memory_limit().
void require_memory(double bytes, const std::string& what);

}  // namespace nefsim
