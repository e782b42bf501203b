#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

// Interposes glibc's allocation entry points, so operator new, cv::fastMalloc (posix_memalign)
// and everything else is counted. Each forwards to glibc's own implementation.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
}

namespace {
std::atomic<uint64_t> g_allocations{0};
// Static TLS of the executable: reading it never allocates, so it is safe inside malloc.
thread_local uint64_t t_allocations = 0;
void count() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
}
}  // namespace

namespace glassfuse::bench {
uint64_t allocations() { return g_allocations.load(std::memory_order_relaxed); }
uint64_t allocations_on_this_thread() { return t_allocations; }
}  // namespace glassfuse::bench

extern "C" {
void* malloc(size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
