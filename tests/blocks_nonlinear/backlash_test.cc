#include <blockwork/blocks/nonlinear/backlash.h>

#include "nonlinear_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

TEST(Backlash, OutputHoldsInsideTheDeadbandAndFollowsWhenPushed) {
  Backlash b(Vec({1.0, 0.0}), Vec({0.25, 0.0}), "b");
  EXPECT_TRUE(b.get_output_port().HasDirectFeedthrough(b.u()));
  ASSERT_EQ(b.witness_functions().size(), 2u);  // none for the entry of width 0
  EXPECT_EQ(b.witness_functions()[0].name, "u0_up");
  EXPECT_EQ(b.witness_functions()[0].direction, CrossingDirection::kRising);
  EXPECT_EQ(b.witness_functions()[1].direction, CrossingDirection::kFalling);
  auto ctx = b.CreateDefaultContext();
  EXPECT_EQ(ctx->discrete_state(), Vec({0.25, 0.0}));
  ctx->FixInputPortValue(b.u(), Vec({0.5, 3.0}));  // inside the band: held; width 0: y = u
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({0.25, 3.0}));
  EXPECT_EQ(b.CalcWitnessValue(*ctx, 0), 0.5 - 0.5 - 0.25);
  EXPECT_EQ(b.CalcWitnessValue(*ctx, 1), 0.5 + 0.5 - 0.25);
  ctx->FixInputPortValue(b.u(), Vec({2.0, 1.0}));  // pushed up: u - w/2
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({1.5, 1.0}));
  EXPECT_TRUE(b.Publish(*ctx).succeeded());  // the re-anchor keeps y
  EXPECT_EQ(ctx->discrete_state(), Vec({1.5, 1.0}));
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({1.5, 1.0}));
  ctx->FixInputPortValue(b.u(), Vec({1.8, 1.0}));  // reversed: held at the anchor
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({1.5, 1.0}));
  EXPECT_TRUE(b.Publish(*ctx).did_nothing());
  ctx->FixInputPortValue(b.u(), Vec({0.5, 1.0}));  // pushed down: u + w/2
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({1.0, 1.0}));
  EXPECT_TRUE(b.HandleWitness(*ctx, 0).did_nothing());
}

// The play operator of a piecewise-monotone input: clamp at each turning
// point (`turns`, ascending) before t, then at t.
double Play(double t, double y0, double half, const std::function<double(double)>& u,
            const std::vector<double>& turns) {
  double y = y0;
  for (double c : turns) {
    if (c >= t) break;
    y = std::clamp(y, u(c) - half, u(c) + half);
  }
  return std::clamp(y, u(t) - half, u(t) + half);
}

// A triangle wave of period 4 and amplitude 1 (u(0) = 0, corners at 1, 3, 5, ...).
double Triangle(double t) {
  const double s = std::fmod(t + 1.0, 4.0);
  return s <= 2.0 ? s - 1.0 : 3.0 - s;
}

TEST(Backlash, ATriangleWaveGivesTheAnalyticPlayOperator) {
  // w = 0.5, y(0) = 0: engaged up at t = 0.25 (y = u - 0.25 up to 0.75), down
  // at 1.5 (y = u + 0.25 down to -0.75), up at 3.5, down at 5.5, ...
  const std::vector<double> corners = {1, 3, 5, 7, 9};
  const std::vector<double> engaged = {0.25, 1.5, 3.5, 5.5, 7.5, 9.5};
  auto source = [](double t, VectorRef u) { u(0) = Triangle(t); };
  for (bool zc : {true, false}) {
    const auto run = nonlinear_test::Drive(std::make_unique<Backlash>(0.5, 0.0, 1, "b", zc), 1, source, 10.0,
                                           corners);
    for (std::size_t k = 0; k < run.t.size(); ++k)
      EXPECT_NEAR(run.y[k](0), Play(run.t[k], 0.0, 0.25, Triangle, corners), 1e-12) << run.t[k];
    for (double t : engaged) {
      if (zc) EXPECT_LT(DistanceToNearest(run.t, t), 1e-8) << t;
      else EXPECT_GT(DistanceToNearest(run.t, t), 1e-4) << t;
    }
    EXPECT_EQ(run.stats.witness_events, zc ? 6 : 0);
    EXPECT_EQ(run.stats.breakpoints, 5);
  }
}

TEST(Backlash, ASmoothInputsTurningPointInsideAStepCostsAtMostItsOvershoot) {
  // u = sin t turns at π/2 + kπ, which no event marks: the hold there is the
  // larger end value of that step, off by at most u's overshoot in the step
  // (about h²/8 for the step h <= 0.01 here).
  const std::vector<double> turns = {M_PI / 2, 3 * M_PI / 2, 5 * M_PI / 2};
  auto sine = [](double t) { return std::sin(t); };
  const auto run = nonlinear_test::Drive(std::make_unique<Backlash>(0.4, 0.0, 1, "b"), 1,
                                         [](double t, VectorRef u) { u(0) = std::sin(t); }, 8.0, {},
                                         nonlinear_test::Tight(0.01));
  double worst = 0.0;
  for (std::size_t k = 0; k < run.t.size(); ++k)
    worst = std::max(worst, std::abs(run.y[k](0) - Play(run.t[k], 0.0, 0.2, sine, turns)));
  EXPECT_LT(worst, 0.01 * 0.01 / 8 + 1e-12);
  // Engaged up at asin 0.2, down at π - asin 0.6 (u + 0.2 = 0.8), up at 2π - asin 0.6.
  // The first is exact; the later ones are where u meets the held value,
  // which is off by the overshoot (<= h²/8), so off in time by <= h²/8 / |u'| = h²/8 / 0.8.
  EXPECT_EQ(run.stats.witness_events, 3);
  EXPECT_LT(DistanceToNearest(run.t, std::asin(0.2)), 1e-8);
  for (double t : {M_PI - std::asin(0.6), 2 * M_PI - std::asin(0.6)})
    EXPECT_LT(DistanceToNearest(run.t, t), 0.01 * 0.01 / 8 / 0.8 + 1e-8) << t;
}

TEST(Backlash, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { Backlash(-0.1, 0.0, 1, "b"); }),
              HasSubstr("Backlash 'b': parameter 'width' is [-0.1]; expected"));
  EXPECT_THAT(ErrorOf([] { Backlash(Vec({1.0}), Vec({0.0, 1.0}), "b"); }),
              HasSubstr("Backlash 'b': parameter 'initial_output' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { Backlash(Vec({1.0}), Vec({NAN}), "b"); }),
              HasSubstr("parameter 'initial_output' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Backlash(Vector(), Vector(), "b"); }), HasSubstr("parameter 'width' is empty"));
  EXPECT_THAT(ErrorOf([] { Backlash(1.0, 0.0, 0, "b"); }), HasSubstr("parameter 'size' is 0"));
}

TEST(Backlash, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("backlash", "b", {{"width", {1, 2}}, {"initial_output", {0.5}}, {"zero_crossings", {0}}});
  const auto& b = dynamic_cast<const Backlash&>(*made);
  EXPECT_EQ(b.get_input_port("u").size(), 2);
  EXPECT_EQ(b.get_output_port("y").size(), 2);
  EXPECT_EQ(b.width(), Vec({1.0, 2.0}));
  EXPECT_FALSE(b.zero_crossings());
  EXPECT_TRUE(b.witness_functions().empty());
  EXPECT_EQ(b.CreateDefaultContext()->discrete_state(), Vec({0.5, 0.5}));
  auto sized = reg.Make("backlash", "b", {{"width", {1}}, {"size", {3}}});
  EXPECT_EQ(dynamic_cast<const Backlash&>(*sized).witness_functions().size(), 6u);
  EXPECT_THAT(reg.Describe("backlash"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
