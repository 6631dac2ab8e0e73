#include <blockwork/blocks/sources/pulse_generator.h>

#include <blockwork/blocks/block_library.h>

#include "blocks/block_test_util.h"
#include "blocks_sources/source_run.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

// The integral from 0 to T of a pulse train of amplitude 1 (closed form).
double PulseIntegral(double period, double width, double delay, double T) {
  if (T <= delay) return 0.0;
  const double periods = std::floor((T - delay) / period);
  const double into = (T - delay) - periods * period;
  return periods * width * period + std::min(into, width * period);
}

TEST(PulseGenerator, DeclaresOneUpdatePerEdgeTimingAndHoldsItsLevel) {
  PulseGenerator pulse(Vec({2.0, -1.0}), Vec({0.1, 0.1}), Vec({0.3, 0.3}), Vec({0.05, 0.05}), "pulse");
  EXPECT_EQ(pulse.size(), 2);
  EXPECT_EQ(pulse.num_input_ports(), 0);
  EXPECT_TRUE(pulse.get_output_port(pulse.y()).feedthrough().empty());
  EXPECT_EQ(pulse.num_discrete_states(), 2);
  ASSERT_EQ(pulse.periodic_discrete_updates().size(), 2u);  // equal timings share the rising and the falling update
  EXPECT_EQ(pulse.periodic_discrete_updates()[0].period, 0.1);
  EXPECT_EQ(pulse.periodic_discrete_updates()[0].offset, 0.05);
  EXPECT_EQ(pulse.periodic_discrete_updates()[1].offset, 0.05 + 0.3 * 0.1);
  EXPECT_EQ(pulse.falling_offset(), Vec({0.05 + 0.3 * 0.1, 0.05 + 0.3 * 0.1}));
  EXPECT_TRUE(pulse.time_breakpoints().empty());
  EXPECT_EQ(pulse.num_initialization_events(), 1);
  // A default context holds the level at t = 0 (before the phase delay: 0).
  auto ctx = pulse.CreateDefaultContext();
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(*ctx), Vec({0.0, 0.0}));
  // The output is the held state, not a function of the context's time.
  ctx->SetTime(0.06);
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(*ctx), Vec({0.0, 0.0}));
  pulse.RunInitializationEvents(*ctx);  // sets the level of the context's time
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(*ctx), Vec({2.0, -1.0}));

  PulseGenerator mixed(Vec({1.0, 1.0, 1.0}), Vec({0.1, 0.2, 0.1}), Vec({0.5, 0.5, 0.5}), Vec({0.0, 0.0, 0.0}), "m");
  EXPECT_EQ(mixed.periodic_discrete_updates().size(), 4u);  // two timings
}

TEST(PulseGenerator, ValueAtIsTheDefinitionAtExactEdges) {
  const double p = 0.1, w = 0.3, r = 0.05;
  PulseGenerator pulse(4.0, p, w, r, 1, "pulse");
  EXPECT_EQ(pulse.ValueAt(0.0)[0], 0.0);
  EXPECT_EQ(pulse.ValueAt(std::nextafter(r, 0.0))[0], 0.0);  // nothing before the phase delay
  for (long k = 0; k < 1000; ++k) {
    const double rise = r + static_cast<double>(k) * p, fall = (r + w * p) + static_cast<double>(k) * p;
    ASSERT_EQ(pulse.ValueAt(rise)[0], 4.0) << "k = " << k;  // right-continuous at both edges
    ASSERT_EQ(pulse.ValueAt(std::nextafter(fall, 0.0))[0], 4.0) << "k = " << k;
    ASSERT_EQ(pulse.ValueAt(fall)[0], 0.0) << "k = " << k;
    ASSERT_EQ(pulse.ValueAt(std::nextafter(rise, 0.0))[0], 0.0) << "k = " << k;
  }
}

TEST(PulseGenerator, TheSolverLandsOnEveryEdgeOverManyPeriods) {
  // 0.1 is not a binary fraction: accumulated time would drift off the edges.
  const double p = 0.1, w = 0.3, r = 0.05, T = 20.0;
  auto run = source_test::IntegrateSource(std::make_unique<PulseGenerator>(1.0, p, w, r, 1, "pulse"),
                                          OutputPortIndex(0), T);
  int edges = 0;
  for (long k = 0;; ++k) {
    const double rise = r + static_cast<double>(k) * p, fall = (r + w * p) + static_cast<double>(k) * p;
    if (rise > T) break;
    ASSERT_LE(source_test::DistanceToNearest(run.step_times, rise), 1e-12) << "rising edge " << k;
    ++edges;
    if (fall > T) break;
    ASSERT_LE(source_test::DistanceToNearest(run.step_times, fall), 1e-12) << "falling edge " << k;
    ++edges;
  }
  EXPECT_EQ(edges, 400);
  EXPECT_EQ(run.stats.discrete_updates, 400);
  // Between edges the integrand is constant, so the integral is exact up to rounding.
  EXPECT_NEAR(run.integral[0], PulseIntegral(p, w, r, T), 1e-10);
}

TEST(PulseGenerator, SimulatedOutputSwitchesAtTheEdgesPerEntry) {
  // Entry 0: period 0.4, high on [0.1, 0.2) + 0.4 k; entry 1: period 0.37, high on [0, 0.222) + 0.37 k.
  // (Edges within 4 ulp of each other are one instant for the simulator; these have none for k < 10.)
  PulseGenerator pulse(Vec({3.0, -2.0}), Vec({0.4, 0.37}), Vec({0.25, 0.6}), Vec({0.1, 0.0}), "pulse");
  std::vector<double> edges;  // in the simulator's arithmetic: offset + k * period
  for (int i = 0; i < 2; ++i) {
    for (long k = 0; k < 10; ++k) {
      edges.push_back(pulse.phase_delay()[i] + static_cast<double>(k) * pulse.period()[i]);
      edges.push_back(pulse.falling_offset()[i] + static_cast<double>(k) * pulse.period()[i]);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) ASSERT_GT(edges[e + 1] - edges[e], 1e-3);
  Simulator sim(pulse);
  sim.Initialize();
  const OutputPort& y = pulse.get_output_port(pulse.y());
  EXPECT_EQ(y.Eval(sim.get_context()), Vec({0.0, -2.0}));
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
    sim.AdvanceTo(edges[e]);  // the events at the edge included: the level from the edge on
    EXPECT_EQ(y.Eval(sim.get_context()), pulse.ValueAt(edges[e])) << "t = " << edges[e];
    const double mid = 0.5 * (edges[e] + edges[e + 1]);
    sim.AdvanceTo(mid);
    EXPECT_EQ(y.Eval(sim.get_context()), pulse.ValueAt(mid)) << "t = " << mid;
  }
}

TEST(PulseGenerator, StartsWithTheLevelOfTheStartTime) {
  PulseGenerator pulse(5.0, 1.0, 0.5, 0.0, 1, "pulse");
  auto ctx = pulse.CreateDefaultContext();
  ctx->SetTime(10.25);  // mid-pulse
  Simulator sim(pulse, std::move(ctx));
  sim.Initialize();
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(sim.get_context())[0], 5.0);
  sim.AdvanceTo(10.75);
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(sim.get_context())[0], 0.0);
  sim.AdvanceTo(11.0);
  EXPECT_EQ(pulse.get_output_port(pulse.y()).Eval(sim.get_context())[0], 5.0);
}

TEST(PulseGenerator, RejectsBadParameters) {
  const std::string width = "PulseGenerator 'p': parameter 'pulse_width' is ";
  for (double bad : {0.0, 1.0, -0.5, 50.0, std::nan("")}) {
    EXPECT_THAT(ErrorOf([&] { PulseGenerator(1.0, 1.0, bad, 0.0, 1, "p"); }),
                HasSubstr("; expected fractions of the period in (0, 1) (not percentages)"))
        << bad;
  }
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, 1.0, 1.5, 0.0, 1, "p"); }), HasSubstr(width + "[1.5]"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(Vec({1, 1}), Vec({1, 1}), Vec({0.5, 1.0}), Vec({0, 0}), "p"); }),
              HasSubstr("pulse_width[1] = 1"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, 0.0, 0.5, 0.0, 1, "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'period' is [0]; expected"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, -1.0, 0.5, 0.0, 1, "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'period' is [-1]; expected"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, INFINITY, 0.5, 0.0, 1, "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'period' is [inf]; expected"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, 1.0, 0.5, -0.1, 1, "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'phase_delay' is [-0.1]; expected"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(NAN, 1.0, 0.5, 0.0, 1, "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'amplitude' is [nan]"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(Vec({1, 2}), Vec({1}), Vec({0.5, 0.5}), Vec({0, 0}), "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'period' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(Vector(0), Vector(0), Vector(0), Vector(0), "p"); }),
              HasSubstr("PulseGenerator 'p': parameter 'amplitude' is empty"));
  EXPECT_THAT(ErrorOf([] { PulseGenerator(1.0, 1.0, 1e-20, 1e6, 1, "p"); }),
              HasSubstr("a pulse of a duration that the time resolution"));
}

TEST(PulseGenerator, RegistryBuildsItWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  auto block = registry.Make("pulse_generator", "p",
                             {{"amplitude", {2, 3}}, {"period", {0.5}}, {"pulse_width", {0.25}}, {"phase_delay", {1}}});
  auto* pulse = dynamic_cast<PulseGenerator*>(block.get());
  ASSERT_NE(pulse, nullptr);
  EXPECT_EQ(pulse->amplitude(), Vec({2, 3}));
  EXPECT_EQ(pulse->period(), Vec({0.5, 0.5}));
  EXPECT_EQ(pulse->pulse_width(), Vec({0.25, 0.25}));
  EXPECT_EQ(pulse->phase_delay(), Vec({1, 1}));
  EXPECT_EQ(pulse->get_output_port(pulse->y()).name(), "y");
  auto sized = registry.Make("pulse_generator", "p", {{"size", {3}}});
  EXPECT_EQ(sized->get_output_port().size(), 3);
  EXPECT_THAT(registry.Describe("pulse_generator"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("pulse_generator", "p", {{"pulse_width", {50}}}); }),
              HasSubstr("parameter 'pulse_width' is [50]; expected fractions of the period in (0, 1)"));
}

TEST(PulseGenerator, EvaluationAllocatesNothing) {
  PulseGenerator block(Vec({1.0, 2.0}), Vec({0.1, 0.2}), Vec({0.5, 0.25}), Vec({0.0, 0.05}), "p");
  auto ctx = block.CreateDefaultContext();
  Vector y(2), next(2);
  EXPECT_EQ(test::CountAllocations([&] { block.CalcOutput(*ctx, block.y(), y); }), 0);
  EXPECT_EQ(test::CountAllocations([&] { block.CalcDiscreteUpdate(*ctx, next); }), 0);
}

}  // namespace
}  // namespace blockwork
