#pragma once
// Refusing work that cannot fit in memory before it is attempted: with Linux's overcommit a
// too-large allocation often "succeeds" and the process is killed later, without a message.

#include <string>

namespace nefsim {

/// This machine's physical memory in bytes (0 when it cannot be read).
double physical_memory_bytes();

/// Throws nefsim::Error("<what> needs at least X GiB, more than this machine's Y GiB") when
/// `bytes` exceeds 80% of physical memory.
void require_memory(double bytes, const std::string& what);

}  // namespace nefsim
