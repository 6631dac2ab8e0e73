#include "support/allocation_counter.h"

#include <cstdlib>
#include <new>

namespace blockwork::test {
std::atomic<long> g_allocation_count{0};
std::atomic<bool> g_allocation_counting{false};
}  // namespace blockwork::test

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer replaces malloc; count operator new only.
namespace blockwork::test {
const bool kCountsMalloc = false;
}
void* operator new(std::size_t n) {
  if (blockwork::test::g_allocation_counting) ++blockwork::test::g_allocation_count;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#else
// glibc lets a program replace malloc; forward to its own implementation.
// operator new calls malloc, so this counts both.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  if (blockwork::test::g_allocation_counting) ++blockwork::test::g_allocation_count;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  if (blockwork::test::g_allocation_counting) ++blockwork::test::g_allocation_count;
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  if (blockwork::test::g_allocation_counting) ++blockwork::test::g_allocation_count;
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
namespace blockwork::test {
const bool kCountsMalloc = true;
}
#endif
