#include "allocation_meter.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__)
#define NEFSIM_HEAP_METER_MALLINFO 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NEFSIM_HEAP_METER_MALLINFO 1
#endif
#endif

namespace nefsim::cli {

#ifdef NEFSIM_HEAP_METER_MALLINFO

std::size_t live_heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}
std::size_t peak_heap_bytes() { return live_heap_bytes(); }
std::string heap_meter_method() { return "mallinfo2 (sanitizer build: heap in use at the end, a lower bound)"; }

#else

namespace {
// Relaxed: the counters order nothing; the peak is a running maximum. Signed, so that a
// block some library allocated past these functions and frees through them cannot wrap it.
std::atomic<long long> g_live{0}, g_peak{0};

void add(void* p) {
  if (!p) return;
  const auto size = static_cast<long long>(malloc_usable_size(p));
  const long long now = g_live.fetch_add(size, std::memory_order_relaxed) + size;
  long long peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}
void remove(void* p) {
  if (p) g_live.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
}
}  // namespace

std::size_t live_heap_bytes() { return static_cast<std::size_t>(std::max(0LL, g_live.load(std::memory_order_relaxed))); }
std::size_t peak_heap_bytes() { return static_cast<std::size_t>(g_peak.load(std::memory_order_relaxed)); }
std::string heap_meter_method() { return "malloc interposition (live heap blocks, peak over the process)"; }

#endif

}  // namespace nefsim::cli

#ifndef NEFSIM_HEAP_METER_MALLINFO

// glibc's own implementations, which the interposed functions below forward to.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  void* p = __libc_malloc(n);
  nefsim::cli::add(p);
  return p;
}
void* calloc(std::size_t n, std::size_t size) {
  void* p = __libc_calloc(n, size);
  nefsim::cli::add(p);
  return p;
}
void* realloc(void* old, std::size_t n) {
  nefsim::cli::remove(old);
  void* p = __libc_realloc(old, n);
  // A failed realloc keeps the old block, which is still live.
  nefsim::cli::add(p ? p : (n ? old : nullptr));
  return p;
}
void free(void* p) {
  nefsim::cli::remove(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
  void* p = __libc_memalign(alignment, n);
  nefsim::cli::add(p);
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

#endif
