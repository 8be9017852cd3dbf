#pragma once
// The peak of live heap memory of this process (`peak_allocated_mib` in a run's summary).
// The nefsim executable interposes glibc's malloc family (malloc, calloc, realloc, free,
// aligned forms) and adds malloc_usable_size of every block to a live-bytes counter, so it
// sees every allocation of the engine: std containers, Eigen matrices (Eigen allocates with
// malloc) and yaml-cpp. Not counted: memory a library maps itself (OpenBLAS's buffers), code
// and stacks, which RSS includes. Under AddressSanitizer, which owns malloc, the same counters
// are fed by ASan's malloc and free hooks instead.

#include <cstddef>
#include <string>

namespace nefsim::cli {

/// Bytes live on the heap now, and the most there have been since the process started.
std::size_t live_heap_bytes();
std::size_t peak_heap_bytes();
/// How the figures are measured: malloc interposition, or ASan's hooks in a sanitizer build.
std::string heap_meter_method();

}  // namespace nefsim::cli
