// Counts heap allocations made while a function runs, for the tests that
// prove evaluation does not allocate. Link tests/support/allocation_counter.cc.
#pragma once

#include <atomic>
#include <utility>

namespace blockwork::test {

/// True when malloc itself is counted (Eigen allocates with malloc); false
/// under AddressSanitizer, which owns malloc: then only operator new counts.
extern const bool kCountsMalloc;
extern std::atomic<long> g_allocation_count;
extern std::atomic<bool> g_allocation_counting;

template <class F>
long CountAllocations(F&& f) {
  g_allocation_count = 0;
  g_allocation_counting = true;
  std::forward<F>(f)();
  g_allocation_counting = false;
  return g_allocation_count.load();
}

}  // namespace blockwork::test
