// The allocation counter of the allocation tests (allocation_counter.hpp): malloc and its kin
// replaced through glibc's __libc_* entry points.
#include "allocation_counter.hpp"

#include <cerrno>
#include <cstddef>

namespace fetire::test {
std::atomic<bool> counting{false};
std::atomic<long long> allocations{0};
} // namespace fetire::test

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
namespace {
void count() {
  if (fetire::test::counting.load(std::memory_order_relaxed))
    fetire::test::allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) noexcept {
  count();
  *p = __libc_memalign(alignment, size);
  return *p != nullptr ? 0 : ENOMEM;
}
}
#endif

