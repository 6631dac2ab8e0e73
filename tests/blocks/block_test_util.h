// Helpers shared by the primitive-block tests.
#pragma once

#include "framework/context.h"
#include "framework/system.h"
#include "framework/types.h"

#include <string>

namespace blockwork {
namespace block_test {

/// The message of the blockwork::Error thrown by f, or "(no error)".
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

inline Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

}  // namespace block_test
}  // namespace blockwork
