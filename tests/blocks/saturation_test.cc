#include <blockwork/blocks/saturation.h>

#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"
#include "support/step_times.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Saturation, ClampsEntrywise) {
  Saturation s(Vec({-1.0, 0.0, -kInf}), Vec({1.0, 2.0, 5.0}), "sat");
  EXPECT_TRUE(s.get_output_port().HasDirectFeedthrough(s.u()));
  auto ctx = s.CreateDefaultContext();
  ctx->FixInputPortValue(s.u(), Vec({-3.0, 1.5, -1e300}));
  EXPECT_EQ(s.get_output_port().Eval(*ctx), Vec({-1.0, 1.5, -1e300}));
  ctx->FixInputPortValue(s.u(), Vec({0.25, 7.0, 9.0}));
  EXPECT_EQ(s.get_output_port().Eval(*ctx), Vec({0.25, 2.0, 5.0}));
  Vector y(3);
  EXPECT_EQ(test::CountAllocations([&] { s.CalcOutput(*ctx, s.y(), y); }), 0);
}

TEST(Saturation, ScalarLimitsAndEqualLimits) {
  Saturation s(-0.5, 0.5, 2, "sat");
  auto ctx = s.CreateDefaultContext();
  ctx->FixInputPortValue(s.u(), Vec({-2.0, 0.1}));
  EXPECT_EQ(s.get_output_port().Eval(*ctx), Vec({-0.5, 0.1}));
  Saturation pin(3.0, 3.0, 1, "pin");  // lower == upper is allowed: a constant
  auto pctx = pin.CreateDefaultContext();
  pctx->FixInputPortValue(pin.u(), Vec({-8.0}));
  EXPECT_EQ(pin.get_output_port().Eval(*pctx), Vec({3.0}));
}

TEST(Saturation, RejectsBadLimits) {
  EXPECT_THAT(ErrorOf([] { Saturation(Vec({0.0, 2.0}), Vec({1.0, 1.0}), "sat"); }),
              HasSubstr("Saturation 'sat': parameter 'lower' is [0, 2]; expected lower <= upper entrywise, but "
                        "lower[1] = 2 > upper[1] = 1"));
  EXPECT_THAT(ErrorOf([] { Saturation(Vec({0.0, 2.0}), Vec({1.0}), "sat"); }),
              HasSubstr("Saturation 'sat': parameter 'upper' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([] { Saturation(Vector(0), Vector(0), "sat"); }),
              HasSubstr("Saturation 'sat': parameter 'lower' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Saturation(Vec({std::numeric_limits<double>::quiet_NaN()}), Vec({1.0}), "sat"); }),
              HasSubstr("Saturation 'sat': parameter 'lower' is [nan]; expected no NaN entries"));
  EXPECT_THAT(ErrorOf([] { Saturation(-1.0, 1.0, 0, "sat"); }),
              HasSubstr("Saturation 'sat': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Saturation(1.0, -1.0, 1, "sat"); }),
              HasSubstr("lower[0] = 1 > upper[0] = -1"));
}

// Step times of u = 0.7 t - 1.3 through Saturation(-0.5, 0.5) to t = 4, and
// max |y - clamp(u)| over them.
struct RampRun {
  std::vector<double> t;
  double max_error{0.0};
  long witness_events{0};
};
RampRun SaturateRamp(bool zero_crossings) {
  DiagramBuilder b("ramp");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = 0.7 * t - 1.3; }), "src");
  auto* sat = b.AddSystem<Saturation>(-0.5, 0.5, 1, "sat", zero_crossings);
  b.Connect(src->get_output_port(), sat->get_input_port());
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  config.max_step = 0.1;
  Simulator sim(*d, config);
  RampRun run;
  sim.set_monitor([&](const Context& root) {
    run.t.push_back(root.time());
    const double y = sat->get_output_port().Eval(root.GetSubsystemContext(*sat))(0);
    run.max_error = std::max(run.max_error, std::abs(y - std::clamp(0.7 * root.time() - 1.3, -0.5, 0.5)));
    return MonitorStatus::Continue();
  });
  sim.AdvanceTo(4.0);
  run.witness_events = sim.stats().witness_events;
  return run;
}

TEST(Saturation, ZeroCrossingsLandOnTheLimitsAndChangeNoOutput) {
  const double inf = kInf;
  Saturation s(Vec({-1.0, -inf}), Vec({1.0, 2.0}), "sat");
  EXPECT_TRUE(s.zero_crossings());
  ASSERT_EQ(s.witness_functions().size(), 3u);  // finite limits only
  EXPECT_EQ(s.witness_functions()[0].name, "u0_lower");
  EXPECT_EQ(s.witness_functions()[1].name, "u0_upper");
  EXPECT_EQ(s.witness_functions()[2].name, "u1_upper");
  EXPECT_EQ(s.witness_functions()[2].direction, CrossingDirection::kBoth);
  auto ctx = s.CreateDefaultContext();
  ctx->FixInputPortValue(s.u(), Vec({0.25, 3.0}));
  EXPECT_EQ(s.CalcWitnessValue(*ctx, 0), 1.25);
  EXPECT_EQ(s.CalcWitnessValue(*ctx, 2), 1.0);
  EXPECT_TRUE(s.HandleWitness(*ctx, 0).did_nothing());
  // The same output with the option off, for the same input.
  Saturation plain(Vec({-1.0, -inf}), Vec({1.0, 2.0}), "sat", false);
  EXPECT_TRUE(plain.witness_functions().empty());
  auto pctx = plain.CreateDefaultContext();
  pctx->FixInputPortValue(plain.u(), Vec({0.25, 3.0}));
  EXPECT_EQ(plain.get_output_port().Eval(*pctx), s.get_output_port().Eval(*ctx));

  // u = 0.7 t - 1.3 reaches -0.5 at t = 0.8/0.7 and 0.5 at t = 1.8/0.7.
  const RampRun on = SaturateRamp(true), off = SaturateRamp(false);
  EXPECT_LT(test::DistanceToNearest(on.t, 0.8 / 0.7), 1e-8);
  EXPECT_LT(test::DistanceToNearest(on.t, 1.8 / 0.7), 1e-8);
  EXPECT_EQ(on.witness_events, 2);
  EXPECT_GT(test::DistanceToNearest(off.t, 0.8 / 0.7), 1e-3);
  EXPECT_GT(test::DistanceToNearest(off.t, 1.8 / 0.7), 1e-3);
  EXPECT_EQ(off.witness_events, 0);
  EXPECT_EQ(on.max_error, 0.0);
  EXPECT_EQ(off.max_error, 0.0);
}

TEST(Saturation, ZeroCrossingsByName) {
  auto on = MakeBlock("saturation", "s", {{"lower", {-1}}, {"upper", {1}}, {"size", {2}}});
  EXPECT_TRUE(static_cast<const Saturation&>(*on).zero_crossings());
  EXPECT_EQ(static_cast<const Saturation&>(*on).witness_functions().size(), 4u);
  auto off = MakeBlock("saturation", "s", {{"lower", {-1, 0}}, {"upper", {1}}, {"zero_crossings", {0}}});
  const auto& sat = static_cast<const Saturation&>(*off);
  EXPECT_FALSE(sat.zero_crossings());
  EXPECT_TRUE(sat.witness_functions().empty());
  EXPECT_EQ(sat.get_input_port("u").size(), 2);
  EXPECT_EQ(sat.upper(), Vec({1.0, 1.0}));
  EXPECT_THAT(ErrorOf([] { MakeBlock("saturation", "s", {{"lower", {-1}}, {"upper", {1}}, {"zero_crossings", {2}}}); }),
              HasSubstr("'zero_crossings'"));
}

}  // namespace
}  // namespace blockwork
