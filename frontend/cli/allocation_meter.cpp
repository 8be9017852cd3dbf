#include "allocation_meter.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__)
#define NEFSIM_HEAP_METER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NEFSIM_HEAP_METER_SANITIZER 1
#endif
#endif

#ifdef NEFSIM_HEAP_METER_SANITIZER
// From the sanitizer runtime's allocator interface (sanitizer/allocator_interface.h, which
// GCC's packages do not always install).
extern "C" {
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                  std::size_t),
                                              void (*free_hook)(const volatile void*));
std::size_t __sanitizer_get_allocated_size(const volatile void* p);
}
#endif

namespace nefsim::cli {
namespace {

// Relaxed: the counters order nothing; the peak is a running maximum. Signed, so that a
// block allocated before counting began and freed after cannot wrap the live count.
std::atomic<long long> g_live{0}, g_peak{0};

void add_bytes(std::size_t n) {
  const auto size = static_cast<long long>(n);
  const long long now = g_live.fetch_add(size, std::memory_order_relaxed) + size;
  long long peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}
void remove_bytes(std::size_t n) {
  g_live.fetch_sub(static_cast<long long>(n), std::memory_order_relaxed);
}

#ifdef NEFSIM_HEAP_METER_SANITIZER
// AddressSanitizer owns malloc, so its hooks report every allocation instead; the free hook
// runs while the block is still allocated, so its size can be asked for.
void on_malloc(const volatile void*, std::size_t size) { add_bytes(size); }
void on_free(const volatile void* p) {
  if (p) remove_bytes(__sanitizer_get_allocated_size(p));
}
struct InstallHooks {
  InstallHooks() { __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free); }
} install_hooks;
#endif

}  // namespace

std::size_t live_heap_bytes() {
  return static_cast<std::size_t>(std::max(0LL, g_live.load(std::memory_order_relaxed)));
}
std::size_t peak_heap_bytes() {
  return static_cast<std::size_t>(g_peak.load(std::memory_order_relaxed));
}

#ifdef NEFSIM_HEAP_METER_SANITIZER
std::string heap_meter_method() {
  return "AddressSanitizer malloc hooks (sanitizer build; its own block sizes)";
}
#else
std::string heap_meter_method() {
  return "malloc interposition (live heap blocks, peak over the process)";
}

// The interposed functions below count through these.
void count_block(void* p) {
  if (p) add_bytes(malloc_usable_size(p));
}
void uncount_block(void* p) {
  if (p) remove_bytes(malloc_usable_size(p));
}
#endif

}  // namespace nefsim::cli

// What the run library reads for a run's peak_allocated_mib (run/src/process_figures.cpp
// declares these weak, so programs without a meter link too).
extern "C" std::size_t nefsim_heap_meter_peak_bytes() { return nefsim::cli::peak_heap_bytes(); }
extern "C" const char* nefsim_heap_meter_method() {
  static const std::string method = nefsim::cli::heap_meter_method();
  return method.c_str();
}

#ifndef NEFSIM_HEAP_METER_SANITIZER

// glibc's own implementations, which the interposed functions forward to. Their names are
// glibc's (reserved), and the interposed functions name their parameters as glibc's headers
// do not, so those two checks are off here.
// NOLINTBEGIN(bugprone-reserved-identifier, readability-inconsistent-declaration-parameter-name)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  void* p = __libc_malloc(n);
  nefsim::cli::count_block(p);
  return p;
}
void* calloc(std::size_t n, std::size_t size) {
  void* p = __libc_calloc(n, size);
  nefsim::cli::count_block(p);
  return p;
}
void* realloc(void* old, std::size_t n) {
  nefsim::cli::uncount_block(old);
  void* p = __libc_realloc(old, n);
  // A failed realloc keeps the old block, which is still live.
  nefsim::cli::count_block(p ? p : (n ? old : nullptr));
  return p;
}
void free(void* p) {
  nefsim::cli::uncount_block(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
  void* p = __libc_memalign(alignment, n);
  nefsim::cli::count_block(p);
  return p;
}
void* aligned_alloc(std::size_t alignment, std::size_t n) { return memalign(alignment, n); }
void* valloc(std::size_t n) { return memalign(static_cast<std::size_t>(sysconf(_SC_PAGESIZE)), n); }
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = memalign(alignment, n);
  if (!p && n) return ENOMEM;
  *out = p;
  return 0;
}
}
// NOLINTEND(bugprone-reserved-identifier, readability-inconsistent-declaration-parameter-name)

#endif
