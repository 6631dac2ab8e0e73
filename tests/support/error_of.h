// The message of the blockwork::Error that `f` throws, or "(no error)", so
// tests can assert on error messages in one line.
#pragma once

#include <blockwork/framework/types.h>

#include <string>
#include <utility>

namespace blockwork::test {

template <class F>
std::string ErrorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace blockwork::test
