#include <blockwork/blocks/product.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Product, EntrywiseProduct) {
  Product p(3, "p");
  EXPECT_EQ(p.get_input_port(p.u0()).name(), "u0");
  EXPECT_EQ(p.get_input_port(p.u1()).name(), "u1");
  EXPECT_TRUE(p.get_output_port().HasDirectFeedthrough(p.u0()));
  EXPECT_TRUE(p.get_output_port().HasDirectFeedthrough(p.u1()));
  auto ctx = p.CreateDefaultContext();
  ctx->FixInputPortValue(p.u0(), Vec({1.0, -2.0, 3.0}));
  ctx->FixInputPortValue(p.u1(), Vec({4.0, 5.0, -0.5}));
  EXPECT_EQ(p.get_output_port().Eval(*ctx), Vec({4.0, -10.0, -1.5}));
  Vector y(3);
  EXPECT_EQ(test::CountAllocations([&] { p.CalcOutput(*ctx, p.y(), y); }), 0);
}

TEST(Product, RejectsBadSize) {
  EXPECT_THAT(ErrorOf([] { Product(0, "p"); }), HasSubstr("Product 'p': parameter 'size' is 0; expected a size > 0"));
}

}  // namespace
}  // namespace blockwork
