#include <blockwork/blocks/nonlinear/dead_zone.h>

#include "nonlinear_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

TEST(DeadZone, OutputsTheDefinition) {
  const double inf = std::numeric_limits<double>::infinity();
  DeadZone dz(Vec({-1.0, 0.0, -inf}), Vec({1.0, 2.0, 0.5}), "dz");
  EXPECT_TRUE(dz.get_output_port().HasDirectFeedthrough(dz.u()));
  EXPECT_EQ(dz.witness_functions().size(), 5u);  // none for the infinite edge
  auto ctx = dz.CreateDefaultContext();
  ctx->FixInputPortValue(dz.u(), Vec({-3.0, 1.0, -1e300}));
  EXPECT_EQ(dz.get_output_port().Eval(*ctx), Vec({-2.0, 0.0, 0.0}));
  ctx->FixInputPortValue(dz.u(), Vec({0.5, 5.0, 0.75}));
  EXPECT_EQ(dz.get_output_port().Eval(*ctx), Vec({0.0, 3.0, 0.25}));
  ctx->FixInputPortValue(dz.u(), Vec({1.0, 0.0, 0.5}));  // at the edges: 0
  EXPECT_EQ(dz.get_output_port().Eval(*ctx), Vec({0.0, 0.0, 0.0}));
  EXPECT_EQ(dz.CalcWitnessValue(*ctx, 0), 2.0);  // u0 - lower0
  EXPECT_EQ(dz.CalcWitnessValue(*ctx, 1), 0.0);  // u0 - upper0
  Vector y(3);
  EXPECT_EQ(test::CountAllocations([&] { dz.CalcOutput(*ctx, dz.y(), y); }), 0);
}

TEST(DeadZone, TheSolverLandsOnTheEdgesOfARamp) {
  // u = 0.7 t - 1.3 leaves the zone [-0.5, 0.5] ... enters it at t = 0.8/0.7, leaves it at t = 1.8/0.7.
  auto ramp = [](double t, VectorRef u) { u(0) = 0.7 * t - 1.3; };
  const double t_in = 0.8 / 0.7, t_out = 1.8 / 0.7;
  const auto on = nonlinear_test::Drive(std::make_unique<DeadZone>(-0.5, 0.5, 1, "dz"), 1, ramp, 4.0);
  EXPECT_LT(DistanceToNearest(on.t, t_in), 1e-8);
  EXPECT_LT(DistanceToNearest(on.t, t_out), 1e-8);
  EXPECT_EQ(on.stats.witness_events, 2);
  for (std::size_t k = 0; k < on.t.size(); ++k) {
    const double u = 0.7 * on.t[k] - 1.3;
    EXPECT_NEAR(on.y[k](0), u > 0.5 ? u - 0.5 : u < -0.5 ? u + 0.5 : 0.0, 1e-12) << on.t[k];
  }
  const auto off = nonlinear_test::Drive(std::make_unique<DeadZone>(-0.5, 0.5, 1, "dz", false), 1, ramp, 4.0);
  EXPECT_GT(DistanceToNearest(off.t, t_in), 1e-3);
  EXPECT_GT(DistanceToNearest(off.t, t_out), 1e-3);
  EXPECT_EQ(off.stats.witness_events, 0);
}

TEST(DeadZone, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { DeadZone(Vec({0.0, 2.0}), Vec({1.0, 1.0}), "dz"); }),
              HasSubstr("DeadZone 'dz': parameter 'lower' is [0, 2]; expected lower <= upper entrywise, but "
                        "lower[1] = 2 > upper[1] = 1"));
  EXPECT_THAT(ErrorOf([] { DeadZone(Vec({0.0}), Vec({1.0, 1.0}), "dz"); }),
              HasSubstr("DeadZone 'dz': parameter 'upper' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { DeadZone(-1.0, 1.0, 0, "dz"); }),
              HasSubstr("DeadZone 'dz': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { DeadZone(Vec({NAN}), Vec({1.0}), "dz"); }), HasSubstr("no NaN entries"));
}

TEST(DeadZone, ByName) {
  const BlockRegistry r = nonlinear_test::NonlinearRegistry();
  auto made = r.Make("dead_zone", "dz", {{"lower", {-1}}, {"upper", {1, 2}}, {"zero_crossings", {0}}});
  const auto& dz = dynamic_cast<const DeadZone&>(*made);
  EXPECT_EQ(dz.get_input_port("u").size(), 2);
  EXPECT_EQ(dz.get_output_port("y").size(), 2);
  EXPECT_EQ(dz.lower(), Vec({-1.0, -1.0}));
  EXPECT_EQ(dz.upper(), Vec({1.0, 2.0}));
  EXPECT_FALSE(dz.zero_crossings());
  EXPECT_TRUE(dz.witness_functions().empty());
  auto sized = r.Make("dead_zone", "dz", {{"lower", {-1}}, {"upper", {1}}, {"size", {3}}});
  EXPECT_EQ(sized->get_input_port("u").size(), 3);
  EXPECT_EQ(dynamic_cast<const DeadZone&>(*sized).witness_functions().size(), 6u);
  EXPECT_THAT(r.Describe("dead_zone"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
