// Helpers of the nonlinear-block tests: drive a one-input block with a
// function of time, record every step, find the step nearest a time.
#pragma once

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/error_of.h"
#include "support/step_times.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace blockwork::nonlinear_test {

using test::ErrorOf;

inline Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

/// Every step of a run: its end time and the block's output there.
struct Trace {
  std::vector<double> t;
  std::vector<Vector> y;
  SimulatorStats stats;
};

/// Tight tolerances, and a largest step so a run without witnesses still
/// takes steps (a diagram of sources alone has only a dummy state).
inline SimulatorConfig Tight(double max_step = 0.1) {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  config.max_step = max_step;
  return config;
}

/// The block's input port 0 fed by u(t) = f(t) (of `size` entries, not
/// smooth at `breakpoints`), simulated to t_final; records the block's
/// output port 0 after every step.
template <class B>
Trace Drive(std::unique_ptr<B> block, int size, std::function<void(double, VectorRef)> f, double t_final,
            std::vector<double> breakpoints = {}, SimulatorConfig config = Tight()) {
  DiagramBuilder b("drive");
  auto* src = b.AddSystem<TimeFunctionSource>(size, TimeFunctionSource::WritingFunction(std::move(f)), "src",
                                              std::move(breakpoints));
  B* blk = b.AddSystem(std::move(block));
  b.Connect(src->get_output_port(), blk->get_input_port(InputPortIndex(0)));
  auto d = b.Build();
  Trace trace;
  Simulator sim(*d, config);
  sim.set_monitor([&](const Context& root) {
    trace.t.push_back(root.time());
    trace.y.push_back(blk->get_output_port(OutputPortIndex(0)).Eval(root.GetSubsystemContext(*blk)));
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(t_final);
  if (r.stopped_early) throw Error("Drive: stopped early: " + r.stop_reason);
  trace.stats = sim.stats();
  return trace;
}

using test::DistanceToNearest;  ///< the distance from t to the nearest recorded step time

/// The registry of this group alone.
inline BlockRegistry NonlinearRegistry() {
  BlockRegistry r;
  internal::RegisterNonlinearBlocks(r);
  return r;
}

}  // namespace blockwork::nonlinear_test
