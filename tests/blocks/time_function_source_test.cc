#include <blockwork/blocks/time_function_source.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(TimeFunctionSource, ReturningFunctionOfTime) {
  TimeFunctionSource src(2, [](double t) { return Vec({std::sin(t), t * t}); }, "src");
  EXPECT_EQ(src.num_input_ports(), 0);
  EXPECT_TRUE(src.get_output_port().feedthrough().empty());
  auto ctx = src.CreateDefaultContext();
  ctx->SetTime(0.5);
  const Vector y = src.get_output_port().Eval(*ctx);
  EXPECT_DOUBLE_EQ(y[0], std::sin(0.5));
  EXPECT_DOUBLE_EQ(y[1], 0.25);
}

TEST(TimeFunctionSource, WrongReturnedSizeNamesBlockAndPort) {
  TimeFunctionSource src(2, [](double t) { return Vec({t, t, t}); }, "src");
  auto ctx = src.CreateDefaultContext();
  ctx->SetTime(0.5);
  EXPECT_THAT(ErrorOf([&] { src.get_output_port().Eval(*ctx); }),
              HasSubstr("TimeFunctionSource 'src': the function returned a vector of size 3 at t = 0.5 for "
                        "output port 'src.y' of size 2"));
}

TEST(TimeFunctionSource, WritingFunctionDoesNotAllocate) {
  TimeFunctionSource src(3, [](double t, VectorRef y) { y << t, 2 * t, 3 * t; }, "src");
  auto ctx = src.CreateDefaultContext();
  ctx->SetTime(2.0);
  Vector y(3);
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 100; ++i) src.CalcOutput(*ctx, src.y(), y);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y, Vec({2.0, 4.0, 6.0}));
}

TEST(TimeFunctionSource, ReturningFunctionAllocatesItsResult) {
  // The documented cost of the convenient form (and a check that the
  // allocation counter used by the no-allocation tests does count).
  TimeFunctionSource src(3, [](double t) { return Vec({t, t, t}); }, "src");
  auto ctx = src.CreateDefaultContext();
  Vector y(3);
  // Eigen allocates with malloc, which the counter sees only outside ASan.
  if (!test::kCountsMalloc) GTEST_SKIP() << "malloc is not counted under the sanitizers";
  EXPECT_GE(test::CountAllocations([&] { src.CalcOutput(*ctx, src.y(), y); }), 1);
}

TEST(TimeFunctionSource, DeclaresBreakpoints) {
  TimeFunctionSource src(1, [](double t) { return Vec({t < 1.0 ? 0.0 : 1.0}); }, "step", {1.0, 2.5});
  EXPECT_EQ(src.time_breakpoints(), (std::vector<double>{1.0, 2.5}));
  TimeFunctionSource none(1, [](double) { return Vec({0.0}); }, "none");
  EXPECT_TRUE(none.time_breakpoints().empty());
}

TEST(TimeFunctionSource, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { TimeFunctionSource(0, [](double) { return Vec({0.0}); }, "src"); }),
              HasSubstr("TimeFunctionSource 'src': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { TimeFunctionSource(1, TimeFunctionSource::ReturningFunction(), "src"); }),
              HasSubstr("TimeFunctionSource 'src': parameter 'f' is empty; expected a callable"));
  EXPECT_THAT(ErrorOf([] { TimeFunctionSource(1, TimeFunctionSource::WritingFunction(), "src"); }),
              HasSubstr("TimeFunctionSource 'src': parameter 'f' is empty; expected a callable"));
  EXPECT_THAT(ErrorOf([] {
                TimeFunctionSource(1, [](double) { return Vec({0.0}); }, "src",
                                   {std::numeric_limits<double>::infinity()});
              }),
              HasSubstr("TimeFunctionSource 'src': parameter 'breakpoints' is inf; expected finite times"));
}

}  // namespace
}  // namespace blockwork
