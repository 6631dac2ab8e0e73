#include "support/allocation_counter.h"

#include <cstdlib>
#include <new>

namespace blockwork::test {
std::atomic<long> g_allocation_count{0};
std::atomic<bool> g_allocation_counting{false};
}  // namespace blockwork::test

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// AddressSanitizer and ThreadSanitizer replace malloc; count operator new only.
namespace blockwork::test {
const bool kCountsMalloc = false;
}
// Every plain, array and nothrow form is replaced, so that memory from any
// of them is released by a matching replaced delete (the standard library
// mixes them, e.g. std::stable_sort's nothrow buffer and sized delete), and
// ASan sees malloc/free pairs only. Aligned forms stay ASan's own, in pairs.
namespace {
void* CountedNew(std::size_t n) noexcept {
  if (blockwork::test::g_allocation_counting) ++blockwork::test::g_allocation_count;
  return std::malloc(n ? n : 1);
}
}  // namespace
void* operator new(std::size_t n) {
  if (void* p = CountedNew(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = CountedNew(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return CountedNew(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return CountedNew(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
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
