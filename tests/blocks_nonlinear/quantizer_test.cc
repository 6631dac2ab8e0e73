#include <blockwork/blocks/nonlinear/quantizer.h>

#include "nonlinear_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

TEST(Quantizer, RoundsToMultiplesOfTheIntervalHalvesAwayFromZero) {
  Quantizer q(Vec({0.5, 2.0}), "q");
  EXPECT_TRUE(q.get_output_port().HasDirectFeedthrough(q.u()));
  auto ctx = q.CreateDefaultContext();
  auto y_at = [&](double u0, double u1) {
    ctx->FixInputPortValue(q.u(), Vec({u0, u1}));
    return Vector(q.get_output_port().Eval(*ctx));
  };
  EXPECT_EQ(y_at(0.2, 2.9), Vec({0.0, 2.0}));
  EXPECT_EQ(y_at(0.3, 3.1), Vec({0.5, 4.0}));
  EXPECT_EQ(y_at(-0.7, -4.9), Vec({-0.5, -4.0}));
  EXPECT_EQ(y_at(0.0, -5.0), Vec({0.0, -6.0}));  // -2.5 intervals: away from zero
  EXPECT_EQ(y_at(0.25, 1.0), Vec({0.5, 2.0}));    // halves: away from zero
  EXPECT_EQ(y_at(-0.25, -1.0), Vec({-0.5, -2.0}));
  // The guards: the mid-points either side of the level k (state 0 and 1;
  // state 2 is the time of the last event).
  ASSERT_EQ(q.witness_functions().size(), 4u);
  EXPECT_EQ(q.witness_functions()[0].name, "u0_up");
  EXPECT_EQ(q.witness_functions()[0].direction, CrossingDirection::kRising);
  EXPECT_EQ(q.witness_functions()[1].name, "u0_down");
  EXPECT_EQ(q.witness_functions()[1].direction, CrossingDirection::kFalling);
  EXPECT_EQ(q.num_discrete_states(), 3);
  ctx->FixInputPortValue(q.u(), Vec({0.7, 3.0}));
  EXPECT_TRUE(q.Publish(*ctx).succeeded());  // level from u: 0.7 -> 1, 3 -> 2 (halves away from zero)
  EXPECT_EQ(ctx->discrete_state().head(2), Vec({1.0, 2.0}));
  EXPECT_DOUBLE_EQ(q.CalcWitnessValue(*ctx, 0), 0.7 - 0.75);
  EXPECT_DOUBLE_EQ(q.CalcWitnessValue(*ctx, 1), 0.7 - 0.25);
  EXPECT_TRUE(q.Publish(*ctx).did_nothing());
  // The handler moves the level; the publish at the same instant leaves it.
  ctx->FixInputPortValue(q.u(), Vec({0.75 - 1e-12, 3.0}));
  ctx->SetTime(2.0);
  EXPECT_TRUE(q.HandleWitness(*ctx, 0).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({2.0, 2.0, 2.0}));
  EXPECT_TRUE(q.Publish(*ctx).did_nothing());
  ctx->SetTime(2.5);  // later, u still below 0.75: re-anchored
  EXPECT_TRUE(q.Publish(*ctx).succeeded());
  EXPECT_EQ(ctx->discrete_state().head(2), Vec({1.0, 2.0}));
  EXPECT_TRUE(q.HandleWitness(*ctx, 3).succeeded());  // entry 1 down
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0, 1.0, 2.5}));
  Vector y(2);
  EXPECT_EQ(test::CountAllocations([&] { q.CalcOutput(*ctx, q.y(), y); }), 0);
}

TEST(Quantizer, TheSolverLandsOnEveryJumpOfARamp) {
  // u = 0.7 t - 1.3, q = 0.5: y jumps where u = ±0.25, ±0.75, ±1.25.
  auto ramp = [](double t, VectorRef u) { u(0) = 0.7 * t - 1.3; };
  std::vector<double> jumps;
  for (double u : {-1.25, -0.75, -0.25, 0.25, 0.75, 1.25}) jumps.push_back((u + 1.3) / 0.7);
  const auto on = nonlinear_test::Drive(std::make_unique<Quantizer>(0.5, 1, "q"), 1, ramp, 4.0);
  for (double t : jumps) EXPECT_LT(DistanceToNearest(on.t, t), 1e-8) << t;
  EXPECT_EQ(on.stats.witness_events, 6);  // exactly one per jump: no false crossing
  for (std::size_t k = 0; k < on.t.size(); ++k) {
    const double u = 0.7 * on.t[k] - 1.3;
    EXPECT_EQ(on.y[k](0), 0.5 * std::round(u / 0.5)) << on.t[k];
  }
  const auto off = nonlinear_test::Drive(std::make_unique<Quantizer>(0.5, 1, "q", false), 1, ramp, 4.0);
  for (double t : jumps) EXPECT_GT(DistanceToNearest(off.t, t), 1e-4) << t;
  EXPECT_EQ(off.stats.witness_events, 0);
}

TEST(Quantizer, LongStepsMissNoJump) {
  // No largest step: the diagram has only the dummy state, so a step may
  // span many jumps; the guards relative to the current level see the first.
  auto ramp = [](double t, VectorRef u) { u(0) = 0.7 * t - 1.3; };
  const auto on = nonlinear_test::Drive(std::make_unique<Quantizer>(0.5, 1, "q"), 1, ramp, 4.0, {},
                                        nonlinear_test::Tight(0.0));
  std::vector<double> jumps;
  for (double u : {-1.25, -0.75, -0.25, 0.25, 0.75, 1.25}) jumps.push_back((u + 1.3) / 0.7);
  for (double t : jumps) EXPECT_LT(DistanceToNearest(on.t, t), 1e-8) << t;
  EXPECT_EQ(on.stats.witness_events, 6);
  EXPECT_LT(on.stats.steps, 40);  // long steps indeed
  for (std::size_t k = 0; k < on.t.size(); ++k)
    EXPECT_EQ(on.y[k](0), 0.5 * std::round((0.7 * on.t[k] - 1.3) / 0.5)) << on.t[k];
  // Down again: u = 1.3 - 0.7 t.
  const auto down = nonlinear_test::Drive(std::make_unique<Quantizer>(0.5, 1, "q"), 1,
                                          [](double t, VectorRef u) { u(0) = 1.3 - 0.7 * t; }, 4.0, {},
                                          nonlinear_test::Tight(0.0));
  for (double t : jumps) EXPECT_LT(DistanceToNearest(down.t, t), 1e-8) << t;
  EXPECT_EQ(down.stats.witness_events, 6);
}

TEST(Quantizer, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { Quantizer(0.0, 1, "q"); }),
              HasSubstr("Quantizer 'q': parameter 'interval' is [0]; expected"));
  EXPECT_THAT(ErrorOf([] { Quantizer(Vec({1.0, -0.5}), "q"); }),
              HasSubstr("Quantizer 'q': parameter 'interval' is [1, -0.5]; expected"));
  EXPECT_THAT(ErrorOf([] { Quantizer(Vec({INFINITY}), "q"); }), HasSubstr("parameter 'interval' is [inf]"));
  EXPECT_THAT(ErrorOf([] { Quantizer(Vector(), "q"); }), HasSubstr("parameter 'interval' is empty"));
  EXPECT_THAT(ErrorOf([] { Quantizer(1.0, -2, "q"); }), HasSubstr("parameter 'size' is -2"));
}

TEST(Quantizer, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("quantizer", "q", {{"interval", {0.25}}, {"size", {3}}, {"zero_crossings", {0}}});
  const auto& q = dynamic_cast<const Quantizer&>(*made);
  EXPECT_EQ(q.get_input_port("u").size(), 3);
  EXPECT_EQ(q.get_output_port("y").size(), 3);
  EXPECT_EQ(q.interval(), Vec({0.25, 0.25, 0.25}));
  EXPECT_FALSE(q.zero_crossings());
  EXPECT_TRUE(q.witness_functions().empty());
  EXPECT_EQ(q.num_discrete_states(), 0);
  auto with = reg.Make("quantizer", "q", {{"interval", {0.25, 1}}});
  EXPECT_EQ(dynamic_cast<const Quantizer&>(*with).witness_functions().size(), 4u);
  EXPECT_THAT(reg.Describe("quantizer"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
