// Helpers of the source-block tests: a source driving an integrator in a
// small diagram, simulated with every step time recorded by the monitor.
#pragma once

#include <blockwork/blocks/integrator.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/simulator.h>

#include "support/step_times.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace blockwork::source_test {

/// What a run of source -> integrator gave.
struct Run {
  std::vector<double> step_times;  ///< the time after every step (the monitor's calls)
  Vector integral;                 ///< the integrator's state at t_final: the integral of the source from 0
  SimulatorStats stats;            ///< the simulator's counts
};

/// Connects output `port` of `source` to an integrator starting at 0 and
/// simulates from 0 to t_final, recording every step time.
inline Run IntegrateSource(std::unique_ptr<LeafSystem> source, OutputPortIndex port, double t_final,
                           SimulatorConfig config = {}) {
  DiagramBuilder b("d");
  LeafSystem* s = b.AddSystem(std::move(source));
  const int n = s->get_output_port(port).size();
  auto* x = b.AddSystem<Integrator>(n, "x");
  b.Connect(s->get_output_port(port), x->get_input_port());
  auto d = b.Build();
  Simulator sim(*d, config);
  Run run;
  test::RecordStepTimes(sim, run.step_times);
  sim.AdvanceTo(t_final);
  run.integral = sim.get_context().GetSubsystemContext(*x).continuous_state();
  run.stats = sim.stats();
  return run;
}

using test::DistanceToNearest;  ///< the distance from t to the nearest of the times (inf if empty)

}  // namespace blockwork::source_test
