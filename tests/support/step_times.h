// The step times of a run, for the tests that check that the solver lands on
// a switch, a breakpoint or an edge.
#pragma once

#include <blockwork/framework/simulator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace blockwork::test {

/// Sets `sim`'s monitor to append the time after every step to `times`
/// (which must outlive the runs).
inline void RecordStepTimes(Simulator& sim, std::vector<double>& times) {
  sim.set_monitor([&times](const Context& c) {
    times.push_back(c.time());
    return MonitorStatus::Continue();
  });
}

/// The distance from `t` to the nearest of `times` (inf if empty).
inline double DistanceToNearest(const std::vector<double>& times, double t) {
  double best = std::numeric_limits<double>::infinity();
  for (double s : times) best = std::min(best, std::abs(s - t));
  return best;
}

}  // namespace blockwork::test
