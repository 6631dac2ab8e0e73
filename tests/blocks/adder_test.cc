#include <blockwork/blocks/adder.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Adder, SignedSum) {
  Adder a("+-+", 2, "sum");
  ASSERT_EQ(a.num_input_ports(), 3);
  EXPECT_EQ(a.get_input_port(a.u(0)).name(), "u0");
  EXPECT_EQ(a.get_input_port(a.u(2)).name(), "u2");
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(a.get_output_port().HasDirectFeedthrough(a.u(i)));
  auto ctx = a.CreateDefaultContext();
  ctx->FixInputPortValue(a.u(0), Vec({1.0, 10.0}));
  ctx->FixInputPortValue(a.u(1), Vec({2.0, 20.0}));
  ctx->FixInputPortValue(a.u(2), Vec({4.0, 40.0}));
  EXPECT_EQ(a.get_output_port().Eval(*ctx), Vec({1.0 - 2.0 + 4.0, 10.0 - 20.0 + 40.0}));
}

// Sizes 1–3 run their own fixed-size code, larger ones the generic code:
// every size and a first input with either sign give the same signed sums.
TEST(Adder, EverySizePathAgreesWithTheDefinition) {
  for (const std::string signs : {"+-+", "-+", "-", "++--"}) {
    for (int m = 1; m <= 5; ++m) {
      Adder a(signs, m, "sum");
      auto ctx = a.CreateDefaultContext();
      Vector expected = Vector::Zero(m);
      for (size_t i = 0; i < signs.size(); ++i) {
        Vector u(m);
        for (int j = 0; j < m; ++j) u(j) = std::ldexp(1.0, static_cast<int>(i)) * (j + 1) + 0.25 * j;
        ctx->FixInputPortValue(a.u(static_cast<int>(i)), u);
        expected += (signs[i] == '-' ? -1.0 : 1.0) * u;
      }
      EXPECT_EQ(a.get_output_port().Eval(*ctx), expected) << "signs " << signs << ", size " << m;
    }
  }
}

TEST(Adder, AllPlusByCount) {
  Adder a(4, 1, "sum");
  EXPECT_EQ(a.signs(), "++++");
  auto ctx = a.CreateDefaultContext();
  for (int i = 0; i < 4; ++i) ctx->FixInputPortValue(a.u(i), Vec({double(i + 1)}));
  EXPECT_EQ(a.get_output_port().Eval(*ctx), Vec({10.0}));
  Adder neg("-", 1, "neg");
  auto nctx = neg.CreateDefaultContext();
  nctx->FixInputPortValue(neg.u(0), Vec({3.0}));
  EXPECT_EQ(neg.get_output_port().Eval(*nctx), Vec({-3.0}));
}

TEST(Adder, EvaluationDoesNotAllocate) {
  Adder a("+--", 3, "sum");
  auto ctx = a.CreateDefaultContext();
  for (int i = 0; i < 3; ++i) ctx->FixInputPortValue(a.u(i), Vector::Constant(3, 1.0));
  Vector y(3);
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 100; ++i) a.CalcOutput(*ctx, a.y(), y);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y, Vector::Constant(3, -1.0));
}

TEST(Adder, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { Adder("+*-", 1, "sum"); }),
              HasSubstr("Adder 'sum': parameter 'signs' is \"+*-\"; expected only '+' and '-' characters "
                        "(character 1 is '*')"));
  EXPECT_THAT(ErrorOf([] { Adder("", 1, "sum"); }),
              HasSubstr("Adder 'sum': parameter 'signs' is \"\"; expected one '+' or '-' per input"));
  EXPECT_THAT(ErrorOf([] { Adder("++", 0, "sum"); }),
              HasSubstr("Adder 'sum': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Adder(0, 2, "sum"); }),
              HasSubstr("Adder 'sum': parameter 'num_inputs' is 0; expected 1 to 4096 inputs (limits::kMaxPorts)"));
}

}  // namespace
}  // namespace blockwork
