#include <blockwork/blocks/constant.h>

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

TEST(Constant, OutputsItsValueWithoutInputs) {
  Constant c(Vec({1.5, -2.0, 3.25}), "c");
  EXPECT_EQ(c.num_input_ports(), 0);
  EXPECT_EQ(c.get_output_port().size(), 3);
  EXPECT_TRUE(c.get_output_port().feedthrough().empty());
  auto ctx = c.CreateDefaultContext();
  EXPECT_EQ(c.get_output_port().Eval(*ctx), Vec({1.5, -2.0, 3.25}));
  Constant s(4.0);
  auto sctx = s.CreateDefaultContext();
  EXPECT_EQ(s.get_output_port().Eval(*sctx), Vec({4.0}));
}

TEST(Constant, ValueIsAParameterOfTheContext) {
  Constant c(Vec({1.0, 2.0}), "c");
  auto a = c.CreateDefaultContext();
  auto b = c.CreateDefaultContext();
  a->get_mutable_numeric_parameter(c.value_parameter()) = Vec({7.0, 8.0});
  EXPECT_EQ(c.get_output_port().Eval(*a), Vec({7.0, 8.0}));
  EXPECT_EQ(c.get_output_port().Eval(*b), Vec({1.0, 2.0}));  // other contexts unaffected
  EXPECT_EQ(c.GetParameterIndex("value"), c.value_parameter());
}

TEST(Constant, EvaluationDoesNotAllocate) {
  Constant c(Vec({1.0, 2.0, 3.0}), "c");
  auto ctx = c.CreateDefaultContext();
  Vector y(3);
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 100; ++i) c.CalcOutput(*ctx, c.y(), y);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y, Vec({1.0, 2.0, 3.0}));
}

TEST(Constant, RejectsBadValues) {
  EXPECT_THAT(ErrorOf([] { Constant(Vector(0), "c"); }),
              HasSubstr("Constant 'c': parameter 'value' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Constant(Vec({1.0, std::numeric_limits<double>::quiet_NaN()}), "c"); }),
              HasSubstr("Constant 'c': parameter 'value' is [1, nan]; expected every entry finite (entry 1"));
  // Values print in their shortest round-trip form, subnormals included.
  EXPECT_THAT(ErrorOf([] { Constant(Vec({0.1, 5e-324, -std::numeric_limits<double>::infinity()}), "c"); }),
              HasSubstr("parameter 'value' is [0.1, 5e-324, -inf]; expected every entry finite (entry 2"));
}

}  // namespace
}  // namespace blockwork
