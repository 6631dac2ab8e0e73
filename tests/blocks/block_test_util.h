// Helpers shared by the primitive-block tests.
#pragma once

#include "support/error_of.h"
#include <blockwork/framework/context.h>
#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <string>

namespace blockwork {
namespace block_test {

/// The message of the blockwork::Error thrown by f, or "(no error)".
using test::ErrorOf;

inline Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

}  // namespace block_test
}  // namespace blockwork
