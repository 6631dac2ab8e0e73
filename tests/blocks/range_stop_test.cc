#include <blockwork/blocks/range_stop.h>

#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

// x' = 1, x(0) = x0, watched by RangeStop(lower, upper).
std::unique_ptr<Diagram> Ramp(double x0, double lower, double upper) {
  DiagramBuilder b("ramp");
  auto* one = b.AddSystem<Constant>(Vec({1.0}), "one");
  auto* x = b.AddSystem<Integrator>(Vec({x0}), "x");
  auto* stop = b.AddSystem<RangeStop>(lower, upper, 1, "stop");
  b.Connect(one->get_output_port(), x->get_input_port());
  b.Connect(x->get_output_port(), stop->get_input_port());
  return b.Build();
}

TEST(RangeStop, EndsTheRunWhereTheInputLeavesTheRange) {
  auto d = Ramp(0.0, -1.0, 2.0);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  const SimulationResult r = sim.AdvanceTo(10.0);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_EQ(r.stopped_by, "ramp/stop");
  EXPECT_THAT(r.stop_reason, HasSubstr("block 'ramp/stop' reached termination at t = 2"));
  EXPECT_THAT(r.stop_reason, HasSubstr("rose above the upper limit 2"));
  EXPECT_NEAR(r.t_final, 2.0, 1e-9);  // the located crossing of x = t
  // A consistent context at the stop: its time, and x = t there.
  EXPECT_EQ(sim.get_context().time(), r.t_final);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), r.t_final, 1e-12);
  EXPECT_EQ(sim.stats().witness_events, 1);
  // The run can go on from there: the input stays above, with no new exit.
  const SimulationResult next = sim.AdvanceTo(3.0);
  EXPECT_FALSE(next.stopped_early);
  EXPECT_EQ(next.reason, SimulationResult::Reason::kReachedFinalTime);
  EXPECT_EQ(next.t_final, 3.0);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), 3.0, 1e-9);
}

TEST(RangeStop, LowerLimitOfAFallingInput) {
  // u = cos t leaves [-0.5, inf) at t = 2π/3.
  DiagramBuilder b("cos");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = std::cos(t); }), "src");
  auto* stop = b.AddSystem<RangeStop>(-0.5, std::numeric_limits<double>::infinity(), 1, "stop");
  b.Connect(src->get_output_port(), stop->get_input_port());
  auto d = b.Build();
  EXPECT_EQ(stop->witness_functions().size(), 1u);  // no witness for the infinite limit
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  const SimulationResult r = sim.AdvanceTo(10.0);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_NEAR(r.t_final, 2.0 * M_PI / 3.0, 1e-8);
  EXPECT_THAT(r.stop_reason, HasSubstr("fell below the lower limit -0.5"));
}

TEST(RangeStop, AnInputOutsideAtTheStartStopsAtTheStart) {
  auto d = Ramp(5.0, -1.0, 2.0);
  Simulator sim(*d);
  const SimulationResult r = sim.AdvanceTo(1.0);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_EQ(r.t_final, 0.0);
  EXPECT_THAT(r.stop_reason, HasSubstr("u[0] = 5 is outside [-1, 2] at the initial time"));
  EXPECT_EQ(sim.stats().steps, 0);
}

TEST(RangeStop, InsideTheRangeTheRunIsUntouched) {
  auto d = Ramp(0.0, -1.0, 20.0);
  Simulator sim(*d);
  const SimulationResult r = sim.AdvanceTo(10.0);
  EXPECT_FALSE(r.stopped_early);
  EXPECT_EQ(r.t_final, 10.0);
  EXPECT_EQ(sim.stats().witness_events, 0);
}

TEST(RangeStop, BadLimitsAndByName) {
  EXPECT_THAT(ErrorOf([] { RangeStop(Vec({1.0}), Vec({0.0}), "r"); }),
              HasSubstr("RangeStop 'r': parameter 'lower' is [1]; expected lower <= upper entrywise"));
  EXPECT_THAT(ErrorOf([] { RangeStop(Vec({NAN}), Vec({0.0}), "r"); }), HasSubstr("no NaN entries"));
  EXPECT_THAT(ErrorOf([] { RangeStop(Vector(), Vector(), "r"); }), HasSubstr("'lower' is empty"));
  auto made = MakeBlock("range_stop", "guard", {{"lower", {-40.0}}, {"upper", {40.0}}, {"size", {2}}});
  const auto& stop = static_cast<const RangeStop&>(*made);
  EXPECT_EQ(stop.get_input_port("u").size(), 2);
  EXPECT_EQ(stop.upper(), Vec({40.0, 40.0}));
  EXPECT_EQ(stop.witness_functions().size(), 4u);
  EXPECT_EQ(stop.witness_functions()[1].name, "u0_above");
}

}  // namespace
}  // namespace blockwork
