#include <blockwork/blocks/nonlinear/rate_limiter.h>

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

TEST(RateLimiter, DerivativeIsTheClampedLag) {
  RateLimiter r(Vec({1.0, 2.0, 1.0}), Vec({0.5, 3.0, 1.0}), Vec({0.1, 0.2, 1.0}), "r");
  EXPECT_FALSE(r.get_output_port().HasDirectFeedthrough(r.u()));
  EXPECT_EQ(r.num_continuous_states(), 3);
  auto ctx = r.CreateDefaultContext();
  ctx->get_mutable_continuous_state() = Vec({0.0, 1.0, 0.25});
  ctx->FixInputPortValue(r.u(), Vec({2.0, -1.0, 0.5}));
  Vector xdot(3);
  r.CalcTimeDerivatives(*ctx, xdot);
  EXPECT_EQ(xdot, Vec({1.0, -3.0, 0.25}));  // rising limit, falling limit, the lag itself
  EXPECT_EQ(r.get_output_port().Eval(*ctx), Vec({0.0, 1.0, 0.25}));
  ASSERT_EQ(r.witness_functions().size(), 6u);
  EXPECT_EQ(r.witness_functions()[0].name, "y0_rising");
  EXPECT_DOUBLE_EQ(r.CalcWitnessValue(*ctx, 0), 20.0 - 1.0);   // (u - y)/tau - rising
  EXPECT_DOUBLE_EQ(r.CalcWitnessValue(*ctx, 3), -10.0 + 3.0);  // entry 1: (u - y)/tau + falling
}

// A step input: a ramp at the rate limit up to the corner time, then the
// exponential approach y = u - r tau exp(-(t - t_c)/tau).
TEST(RateLimiter, StepGivesARampThenTheExponentialApproach) {
  // Entry 0: u = 2, rising 1, tau 0.1: corner at y = 2 - 0.1, t_c = 1.9.
  // Entry 1: u = -1, falling 0.5, tau 0.2: corner at y = -1 + 0.1, t_c = 1.8.
  auto step = [](double, VectorRef u) {
    u(0) = 2.0;
    u(1) = -1.0;
  };
  auto exact = [](double t) {
    return Vec({t < 1.9 ? t : 2.0 - 0.1 * std::exp(-(t - 1.9) / 0.1),
                t < 1.8 ? -0.5 * t : -1.0 + 0.1 * std::exp(-(t - 1.8) / 0.2)});
  };
  auto make = [](bool zc) {
    RateLimiter::Options options;
    options.zero_crossings = zc;
    return std::make_unique<RateLimiter>(Vec({1.0, 5.0}), Vec({5.0, 0.5}), Vec({0.1, 0.2}), "r", options);
  };
  const auto on = nonlinear_test::Drive(make(true), 2, step, 3.0);
  EXPECT_LT(DistanceToNearest(on.t, 1.9), 1e-8);
  EXPECT_LT(DistanceToNearest(on.t, 1.8), 1e-8);
  EXPECT_EQ(on.stats.witness_events, 2);
  for (std::size_t k = 0; k < on.t.size(); ++k)
    EXPECT_LT((on.y[k] - exact(on.t[k])).cwiseAbs().maxCoeff(), 1e-8) << on.t[k];
  const auto off = nonlinear_test::Drive(make(false), 2, step, 3.0);
  EXPECT_GT(DistanceToNearest(off.t, 1.9), 1e-6);
  EXPECT_GT(DistanceToNearest(off.t, 1.8), 1e-6);
  EXPECT_EQ(off.stats.witness_events, 0);
}

TEST(RateLimiter, ASlowInputIsFollowedLikeAFirstOrderLag) {
  // u = 0.5 t never asks for more than the rate 1: y = a (t - tau + tau exp(-t/tau)).
  const auto run = nonlinear_test::Drive(std::make_unique<RateLimiter>(1.0, 1.0, 0.1, 1, "r"), 1,
                                         [](double t, VectorRef u) { u(0) = 0.5 * t; }, 2.0);
  EXPECT_EQ(run.stats.witness_events, 0);
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    const double t = run.t[k];
    EXPECT_NEAR(run.y[k](0), 0.5 * (t - 0.1 + 0.1 * std::exp(-t / 0.1)), 1e-9) << t;
  }
}

TEST(RateLimiter, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { RateLimiter(1.0, 1.0, 0.0, 1, "r"); }),
              HasSubstr("RateLimiter 'r': parameter 'tau' is [0]; expected"));
  EXPECT_THAT(ErrorOf([] { RateLimiter(-1.0, 1.0, 0.1, 1, "r"); }),
              HasSubstr("RateLimiter 'r': parameter 'rising_rate' is [-1]"));
  EXPECT_THAT(ErrorOf([] { RateLimiter(1.0, 0.0, 0.1, 1, "r"); }),
              HasSubstr("RateLimiter 'r': parameter 'falling_rate' is [0]"));
  EXPECT_THAT(ErrorOf([] { RateLimiter(Vec({1.0}), Vec({1.0, 1.0}), Vec({1.0}), "r"); }),
              HasSubstr("parameter 'falling_rate' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { RateLimiter(Vector(), Vector(), Vector(), "r"); }),
              HasSubstr("RateLimiter 'r': parameter 'rising_rate' is empty"));
  EXPECT_THAT(ErrorOf([] {
                RateLimiter::Options o;
                o.initial_value = Vec({1.0, 2.0});
                RateLimiter(1.0, 1.0, 0.1, 1, "r", o);
              }),
              HasSubstr("parameter 'initial_value' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { RateLimiter(1.0, 1.0, 0.1, 0, "r"); }), HasSubstr("parameter 'size' is 0"));
}

TEST(RateLimiter, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("rate_limiter", "r",
                       {{"rising_rate", {1, 2}}, {"falling_rate", {3}}, {"tau", {0.1}}, {"initial_value", {4}},
                        {"zero_crossings", {0}}});
  const auto& r = dynamic_cast<const RateLimiter&>(*made);
  EXPECT_EQ(r.get_input_port("u").size(), 2);
  EXPECT_EQ(r.get_output_port("y").size(), 2);
  EXPECT_EQ(r.rising_rate(), Vec({1.0, 2.0}));
  EXPECT_EQ(r.falling_rate(), Vec({3.0, 3.0}));
  EXPECT_EQ(r.tau(), Vec({0.1, 0.1}));
  EXPECT_FALSE(r.zero_crossings());
  EXPECT_EQ(r.CreateDefaultContext()->continuous_state(), Vec({4.0, 4.0}));
  auto sized = reg.Make("rate_limiter", "r", {{"rising_rate", {1}}, {"falling_rate", {1}}, {"tau", {1}}, {"size", {3}}});
  EXPECT_EQ(dynamic_cast<const RateLimiter&>(*sized).witness_functions().size(), 6u);
  EXPECT_THAT(reg.Describe("rate_limiter"), HasSubstr("output y (size 1) reads no input"));
}

}  // namespace
}  // namespace blockwork
