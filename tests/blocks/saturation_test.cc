#include <blockwork/blocks/saturation.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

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

}  // namespace
}  // namespace blockwork
