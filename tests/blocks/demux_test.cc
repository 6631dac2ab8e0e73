#include <blockwork/blocks/demux.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Demux, Splits) {
  Demux d(5, {2, 1, 2}, "demux");
  ASSERT_EQ(d.num_output_ports(), 3);
  EXPECT_EQ(d.get_output_port(d.y(0)).name(), "y0");
  EXPECT_EQ(d.get_output_port(d.y(2)).name(), "y2");
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(d.get_output_port(d.y(i)).HasDirectFeedthrough(d.u()));
  auto ctx = d.CreateDefaultContext();
  ctx->FixInputPortValue(d.u(), Vec({1.0, 2.0, 3.0, 4.0, 5.0}));
  EXPECT_EQ(d.get_output_port(d.y(0)).Eval(*ctx), Vec({1.0, 2.0}));
  EXPECT_EQ(d.get_output_port(d.y(1)).Eval(*ctx), Vec({3.0}));
  EXPECT_EQ(d.get_output_port(d.y(2)).Eval(*ctx), Vec({4.0, 5.0}));
  Vector y(2);
  EXPECT_EQ(test::CountAllocations([&] { d.CalcOutput(*ctx, d.y(2), y); }), 0);
}

TEST(Demux, RejectsBadSizes) {
  EXPECT_THAT(ErrorOf([] { Demux(4, {2, 1}, "demux"); }),
              HasSubstr("Demux 'demux': parameter 'output_sizes' is [2, 1] (sum 3); expected sizes summing to "
                        "input_size 4"));
  EXPECT_THAT(ErrorOf([] { Demux(0, {1}, "demux"); }),
              HasSubstr("Demux 'demux': parameter 'input_size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Demux(2, {}, "demux"); }),
              HasSubstr("Demux 'demux': parameter 'output_sizes' is empty; expected at least one size"));
  EXPECT_THAT(ErrorOf([] { Demux(2, {3, -1}, "demux"); }),
              HasSubstr("Demux 'demux': parameter 'output_sizes' is [3, -1]; expected every size > 0"));
}

}  // namespace
}  // namespace blockwork
