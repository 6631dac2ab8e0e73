#include <blockwork/blocks/nonlinear/sign.h>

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

double Expected(double u) { return (u > 0 ? 1.0 : u < 0 ? -1.0 : 0.0); }

TEST(Sign, OutputsTheDefinition) {
  Sign b(3, "b");
  EXPECT_TRUE(b.get_output_port().HasDirectFeedthrough(b.u()));
  auto ctx = b.CreateDefaultContext();
  ctx->FixInputPortValue(b.u(), Vec({-2.0, 0.0, 3.5}));
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({-1.0, 0.0, 1.0}));
  ctx->FixInputPortValue(b.u(), Vec({-0.0, 1e-300, -1e-300}));
  EXPECT_EQ(b.get_output_port().Eval(*ctx), Vec({Expected(-0.0), Expected(1e-300), Expected(-1e-300)}));
  ASSERT_EQ(b.witness_functions().size(), 3u);
  EXPECT_EQ(b.witness_functions()[2].name, "u2_zero");
  EXPECT_EQ(b.CalcWitnessValue(*ctx, 2), -1e-300);
  EXPECT_TRUE(b.HandleWitness(*ctx, 0).did_nothing());
}

TEST(Sign, TheSolverLandsOnTheZerosOfASine) {
  // u = sin(2 t) + 0.3 is zero at t = (π + asin 0.3)/2, (2π - asin 0.3)/2, (3π + asin 0.3)/2.
  auto f = [](double t, VectorRef u) { u(0) = std::sin(2 * t) + 0.3; };
  const double a = std::asin(0.3);
  const std::vector<double> zeros = {(M_PI + a) / 2, (2 * M_PI - a) / 2, (3 * M_PI + a) / 2};
  const auto on = nonlinear_test::Drive(std::make_unique<Sign>(1, "b"), 1, f, 5.0);
  for (double t : zeros) EXPECT_LT(DistanceToNearest(on.t, t), 1e-8) << t;
  EXPECT_EQ(on.stats.witness_events, 3);
  for (std::size_t k = 0; k < on.t.size(); ++k)
    EXPECT_EQ(on.y[k](0), Expected(std::sin(2 * on.t[k]) + 0.3)) << on.t[k];
  const auto off = nonlinear_test::Drive(std::make_unique<Sign>(1, "b", false), 1, f, 5.0);
  for (double t : zeros) EXPECT_GT(DistanceToNearest(off.t, t), 1e-4) << t;
  EXPECT_EQ(off.stats.witness_events, 0);
}

TEST(Sign, BadSizeAndByName) {
  EXPECT_THAT(ErrorOf([] { Sign(0, "b"); }), HasSubstr("Sign 'b': parameter 'size' is 0; expected a size > 0"));
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("sign", "b", {{"size", {2}}, {"zero_crossings", {0}}});
  const auto& b = dynamic_cast<const Sign&>(*made);
  EXPECT_EQ(b.get_input_port("u").size(), 2);
  EXPECT_EQ(b.get_output_port("y").size(), 2);
  EXPECT_FALSE(b.zero_crossings());
  EXPECT_TRUE(b.witness_functions().empty());
  EXPECT_EQ(dynamic_cast<const Sign&>(*reg.Make("sign", "b", {{"size", {2}}})).witness_functions().size(), 2u);
  EXPECT_THAT(reg.Describe("sign"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
