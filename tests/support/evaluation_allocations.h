// Evaluates every output, the derivatives and the witness functions of a
// block on its own context and returns how many heap allocations that made
// (design card: no allocation in evaluation). Also checks the results are finite.
#pragma once

#include <blockwork/framework/leaf_system.h>
#include "support/allocation_counter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace blockwork::test {

inline long CountEvaluationAllocations(const LeafSystem& b, const Context& c) {
  std::vector<Vector> outs(b.num_output_ports());
  for (int i = 0; i < b.num_output_ports(); ++i) outs[i].resize(b.get_output_port(OutputPortIndex(i)).size());
  Vector d(b.num_continuous_states());
  double g = 0;
  const long n = CountAllocations([&] {
    for (int i = 0; i < b.num_output_ports(); ++i) b.CalcOutput(c, OutputPortIndex(i), outs[i]);
    if (d.size() > 0) b.CalcTimeDerivatives(c, d);
    for (int w = 0; w < static_cast<int>(b.witness_functions().size()); ++w) g += b.CalcWitnessValue(c, w);
  });
  EXPECT_TRUE(d.allFinite());
  EXPECT_TRUE(std::isfinite(g));
  return n;
}

}  // namespace blockwork::test
