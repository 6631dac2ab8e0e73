// Stepping does not touch the heap: after the first AdvanceTo, further
// integration with discrete updates, witness events and restarts performs
// no allocation (tests/support/allocation_counter counts malloc and new).
#include "simulator/test_systems.h"
#include "support/allocation_counter.h"

#include <gtest/gtest.h>

namespace blockwork::simtest {
namespace {

TEST(SimulatorAllocation, SteppingDoesNotAllocate) {
  for (IntegratorKind kind : kAllIntegrators) {
    Matrix a(2, 2);
    a << 0, 1, -4, -0.2;
    auto rec = WithRecorder(std::make_unique<LinearOde>("osc", a, Vector::Unit(2, 0)), 1.0);
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(*rec.diagram, config);
    sim.AdvanceTo(0.1);  // warm-up: creates the integrator
    const long steps_before = sim.stats().steps;
    // The recorder's own push_back allocates; keep its publishes (period 1)
    // out of the measured interval.
    const long allocations = test::CountAllocations([&] { sim.AdvanceTo(0.99); });
    EXPECT_EQ(allocations, 0) << to_string(kind);
    EXPECT_GT(sim.stats().steps, steps_before + 5) << to_string(kind);
  }
}

TEST(SimulatorAllocation, EventsAllocateOnlyInsideSundialsRestarts) {
  for (IntegratorKind kind : kAllIntegrators) {
    DiagramBuilder builder("alloc");
    Matrix a(2, 2);
    a << 0, 1, -4, -0.2;
    builder.AddSystem<LinearOde>("osc", a, Vector::Unit(2, 0));
    builder.AddSystem<BouncingBall>(1.0, 9.81, 0.9);
    auto* src = builder.AddSystem<TimeSource>("src", [](double t) { return std::sin(t); });
    auto* pick = builder.AddSystem<TestGain>("pick", 1, 1.0);
    auto* sampler = builder.AddSystem<TestSampler>("sampler", 0.05);
    builder.Connect(src->get_output_port(), pick->get_input_port());
    builder.Connect(pick->get_output_port(), sampler->get_input_port());
    auto diagram = builder.Build();
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(*diagram, config);
    sim.AdvanceTo(0.1);  // warm-up: creates the integrator, first restart
    const long restarts_before = sim.stats().reinitializations;
    // 18 updates, an impact at ~0.45 s, 18+ restarts.
    const long allocations = test::CountAllocations([&] { sim.AdvanceTo(1.0); });
    const long restarts = sim.stats().reinitializations - restarts_before;
    EXPECT_GE(restarts, 18) << to_string(kind);
    EXPECT_EQ(sim.stats().witness_events, 1) << to_string(kind);
    if (kind == IntegratorKind::kCvodeAdams || kind == IntegratorKind::kArkodeErk) {
      EXPECT_EQ(allocations, 0) << to_string(kind);
    } else {
      // CVODE/ARKODE re-initialize their linear solver interface on every
      // restart, cloning a matrix: exactly 3 blocks per restart with Debian's
      // SUNDIALS 6.4 (measured). The event loop itself allocates nothing, so
      // one allocation more per event would fail this. (Under the sanitizers
      // the counter sees operator new only, not SUNDIALS' malloc: 0.)
      EXPECT_EQ(allocations, test::kCountsMalloc ? 3 * restarts : 0) << to_string(kind);
    }
  }
  // The counter does see what it must catch.
  static Vector escaped;
  static std::unique_ptr<int> escaped_int;
  EXPECT_GE(test::CountAllocations([] { escaped_int = std::make_unique<int>(1); }), 1);
  if (test::kCountsMalloc) {
    EXPECT_GE(test::CountAllocations([] { escaped = Vector::Zero(64); }), 1);
  }
}

}  // namespace
}  // namespace blockwork::simtest
