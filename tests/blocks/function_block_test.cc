#include <blockwork/blocks/function_block.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(FunctionBlock, ComputesFromTimeAndInput) {
  FunctionBlock f(
      2, 1, [](double t, ConstVectorMap u, VectorRef y) { y[0] = t * u[0] + u[1] * u[1]; }, true, "f");
  EXPECT_TRUE(f.get_output_port().HasDirectFeedthrough(f.u()));
  auto ctx = f.CreateDefaultContext();
  ctx->SetTime(2.0);
  ctx->FixInputPortValue(f.u(), Vec({3.0, -4.0}));
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({22.0}));
  Vector y(1);
  EXPECT_EQ(test::CountAllocations([&] { f.CalcOutput(*ctx, f.y(), y); }), 0);
}

TEST(FunctionBlock, WithoutFeedthroughTheFunctionSeesNoInput) {
  int seen_size = -1;
  FunctionBlock f(
      2, 1,
      [&seen_size](double t, ConstVectorMap u, VectorRef y) {
        seen_size = static_cast<int>(u.size());
        y[0] = std::cos(t);
      },
      false, "f");
  EXPECT_TRUE(f.get_output_port().feedthrough().empty());
  EXPECT_EQ(f.num_input_ports(), 1);
  auto ctx = f.CreateDefaultContext();  // the input need not even be fixed
  ctx->SetTime(0.5);
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({std::cos(0.5)}));
  EXPECT_EQ(seen_size, 0);
}

TEST(FunctionBlock, NoInputPort) {
  FunctionBlock f(0, 2, [](double t, ConstVectorMap, VectorRef y) { y << t, -t; }, true, "f");
  EXPECT_EQ(f.num_input_ports(), 0);
  EXPECT_FALSE(f.u().is_valid());
  EXPECT_TRUE(f.get_output_port().feedthrough().empty());
  auto ctx = f.CreateDefaultContext();
  ctx->SetTime(1.5);
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({1.5, -1.5}));
}

TEST(FunctionBlock, RejectsBadArguments) {
  auto fn = [](double, ConstVectorMap, VectorRef) {};
  EXPECT_THAT(ErrorOf([&] { FunctionBlock(-1, 1, fn, true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'input_size' is -1; expected a size >= 0 (0: no input port)"));
  EXPECT_THAT(ErrorOf([&] { FunctionBlock(1, 0, fn, true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'output_size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { FunctionBlock(1, 1, FunctionBlock::Function(), true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'f' is empty; expected a callable"));
}

}  // namespace
}  // namespace blockwork
