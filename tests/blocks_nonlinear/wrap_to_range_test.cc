#include <blockwork/blocks/nonlinear/wrap_to_range.h>

#include "nonlinear_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

TEST(WrapToRange, WrapsIntoTheHalfOpenRange) {
  WrapToRange w(Vec({-M_PI, 0.0}), Vec({M_PI, 10.0}), "w");
  EXPECT_TRUE(w.get_output_port().HasDirectFeedthrough(w.u()));
  auto ctx = w.CreateDefaultContext();
  auto y_at = [&](double u0, double u1) {
    ctx->FixInputPortValue(w.u(), Vec({u0, u1}));
    return Vector(w.get_output_port().Eval(*ctx));
  };
  EXPECT_EQ(y_at(1.0, 3.0), Vec({1.0, 3.0}));  // inside: unchanged
  EXPECT_EQ(y_at(-M_PI, 0.0), Vec({-M_PI, 0.0}));  // low is in the range
  EXPECT_EQ(y_at(M_PI, 10.0), Vec({-M_PI, 0.0}));  // high is not
  EXPECT_NEAR(y_at(4.0, 23.5)(0), 4.0 - 2 * M_PI, 1e-15);
  EXPECT_EQ(y_at(4.0, 23.5)(1), 3.5);
  EXPECT_EQ(y_at(0.0, -0.5)(1), 9.5);
  EXPECT_EQ(y_at(0.0, -20.0)(1), 0.0);
  const Vector tiny = y_at(0.0, -1e-17);  // rounds to 10, which is outside: low
  EXPECT_EQ(tiny(1), 0.0);
  // The guards: the ends of the period m (state 0 and 1; state 2 is the
  // time of the last event).
  ASSERT_EQ(w.witness_functions().size(), 4u);
  EXPECT_EQ(w.witness_functions()[2].name, "u1_up");
  EXPECT_EQ(w.witness_functions()[3].direction, CrossingDirection::kFalling);
  ctx->FixInputPortValue(w.u(), Vec({4.0, -0.5}));
  EXPECT_TRUE(w.Publish(*ctx).succeeded());  // counts from u: 4 is in [π, 3π), period 1; -0.5 in [-10, 0), period -1
  EXPECT_EQ(ctx->discrete_state().head(2), Vec({1.0, -1.0}));
  EXPECT_DOUBLE_EQ(w.CalcWitnessValue(*ctx, 0), 4.0 + M_PI - 2 * 2 * M_PI);
  EXPECT_DOUBLE_EQ(w.CalcWitnessValue(*ctx, 1), 4.0 + M_PI - 2 * M_PI);
  EXPECT_DOUBLE_EQ(w.CalcWitnessValue(*ctx, 2), -0.5);
  EXPECT_DOUBLE_EQ(w.CalcWitnessValue(*ctx, 3), 9.5);
  EXPECT_TRUE(w.Publish(*ctx).did_nothing());
  ctx->SetTime(1.0);
  EXPECT_TRUE(w.HandleWitness(*ctx, 2).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0, 0.0, 1.0}));
  EXPECT_TRUE(w.Publish(*ctx).did_nothing());  // the instant of its own event
  ctx->SetTime(1.5);
  EXPECT_TRUE(w.Publish(*ctx).succeeded());  // later: u is still in period -1
  EXPECT_EQ(ctx->discrete_state().head(2), Vec({1.0, -1.0}));
}

TEST(WrapToRange, TheSolverLandsOnEveryWrapOfARamp) {
  // u = 2 t + 0.1 wrapped into [-π, π): wraps where u = π, 3π, 5π.
  auto ramp = [](double t, VectorRef u) { u(0) = 2 * t + 0.1; };
  std::vector<double> wraps;
  for (int k : {1, 3, 5}) wraps.push_back((k * M_PI - 0.1) / 2);
  const auto on = nonlinear_test::Drive(std::make_unique<WrapToRange>(-M_PI, M_PI, 1, "w"), 1, ramp, 8.0);
  for (double t : wraps) EXPECT_LT(DistanceToNearest(on.t, t), 1e-8) << t;
  EXPECT_EQ(on.stats.witness_events, 3);  // one per wrap: no false crossing
  for (std::size_t k = 0; k < on.t.size(); ++k) {
    const double u = 2 * on.t[k] + 0.1;
    EXPECT_GE(on.y[k](0), -M_PI);
    EXPECT_LT(on.y[k](0), M_PI);
    EXPECT_NEAR(std::remainder(on.y[k](0) - u, 2 * M_PI), 0.0, 1e-12) << on.t[k];
  }
  const auto off = nonlinear_test::Drive(std::make_unique<WrapToRange>(-M_PI, M_PI, 1, "w", false), 1, ramp, 8.0);
  for (double t : wraps) EXPECT_GT(DistanceToNearest(off.t, t), 1e-4) << t;
  EXPECT_EQ(off.stats.witness_events, 0);
}

TEST(WrapToRange, LongStepsMissNoWrapEitherWay) {
  // No largest step: a step may span many wraps. u = 2 t + 0.1 (up), then
  // u = 0.1 - 2 t (down: wraps where u = -π, -3π, -5π).
  const auto up = nonlinear_test::Drive(std::make_unique<WrapToRange>(-M_PI, M_PI, 1, "w"), 1,
                                        [](double t, VectorRef u) { u(0) = 2 * t + 0.1; }, 8.0, {},
                                        nonlinear_test::Tight(0.0));
  for (int k : {1, 3, 5}) EXPECT_LT(DistanceToNearest(up.t, (k * M_PI - 0.1) / 2), 1e-8) << k;
  EXPECT_EQ(up.stats.witness_events, 3);
  const auto down = nonlinear_test::Drive(std::make_unique<WrapToRange>(-M_PI, M_PI, 1, "w"), 1,
                                          [](double t, VectorRef u) { u(0) = 0.1 - 2 * t; }, 8.0, {},
                                          nonlinear_test::Tight(0.0));
  for (int k : {1, 3, 5}) EXPECT_LT(DistanceToNearest(down.t, (k * M_PI + 0.1) / 2), 1e-8) << k;
  EXPECT_EQ(down.stats.witness_events, 3);
  for (std::size_t k = 0; k < down.t.size(); ++k)
    EXPECT_NEAR(std::remainder(down.y[k](0) - (0.1 - 2 * down.t[k]), 2 * M_PI), 0.0, 1e-12);
}

TEST(WrapToRange, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { WrapToRange(1.0, 1.0, 1, "w"); }),
              HasSubstr("WrapToRange 'w': parameter 'high' is [1]; expected high > low entrywise, but high[0] = 1 "
                        "<= low[0] = 1"));
  EXPECT_THAT(ErrorOf([] { WrapToRange(Vec({0.0, 0.0}), Vec({1.0, -1.0}), "w"); }),
              HasSubstr("high[1] = -1 <= low[1] = 0"));
  EXPECT_THAT(ErrorOf([] { WrapToRange(Vec({0.0}), Vec({INFINITY}), "w"); }),
              HasSubstr("WrapToRange 'w': parameter 'high' is [inf]"));
  EXPECT_THAT(ErrorOf([] { WrapToRange(Vec({0.0}), Vec({1.0, 2.0}), "w"); }),
              HasSubstr("parameter 'high' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { WrapToRange(Vector(), Vector(), "w"); }), HasSubstr("parameter 'low' is empty"));
}

TEST(WrapToRange, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("wrap_to_range", "w", {{"low", {0}}, {"high", {1, 2}}, {"zero_crossings", {0}}});
  const auto& w = dynamic_cast<const WrapToRange&>(*made);
  EXPECT_EQ(w.get_input_port("u").size(), 2);
  EXPECT_EQ(w.get_output_port("y").size(), 2);
  EXPECT_EQ(w.low(), Vec({0.0, 0.0}));
  EXPECT_EQ(w.high(), Vec({1.0, 2.0}));
  EXPECT_FALSE(w.zero_crossings());
  EXPECT_TRUE(w.witness_functions().empty());
  auto sized = reg.Make("wrap_to_range", "w", {{"low", {-1}}, {"high", {1}}, {"size", {3}}});
  EXPECT_EQ(dynamic_cast<const WrapToRange&>(*sized).witness_functions().size(), 6u);
  EXPECT_THAT(reg.Describe("wrap_to_range"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
