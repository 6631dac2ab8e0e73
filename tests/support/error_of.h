// The message of the blockwork::Error that `f` throws, or "(no error)", so
// tests can assert on error messages in one line; and the time a message
// names.
#pragma once

#include <blockwork/framework/types.h>

#include <cstdlib>
#include <limits>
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

/// The number after the first "t = " in `message` (a simulator error's
/// time), or NaN if there is none.
inline double TimeIn(const std::string& message) {
  const auto p = message.find("t = ");
  if (p == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  const char* start = message.c_str() + p + 4;
  char* end = nullptr;
  const double t = std::strtod(start, &end);
  return end == start ? std::numeric_limits<double>::quiet_NaN() : t;
}

}  // namespace blockwork::test
