#include <blockwork/blocks/sources/clock.h>

#include <blockwork/blocks/block_library.h>

#include "blocks/block_test_util.h"
#include "blocks_sources/source_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using ::testing::HasSubstr;

TEST(Clock, OutputsTheTime) {
  auto clock = MakeClock();
  EXPECT_EQ(clock->name(), "clock");
  EXPECT_EQ(clock->num_input_ports(), 0);
  ASSERT_EQ(clock->num_output_ports(), 1);
  EXPECT_EQ(clock->get_output_port(clock->y()).size(), 1);
  EXPECT_TRUE(clock->get_output_port(clock->y()).feedthrough().empty());
  auto ctx = clock->CreateDefaultContext();
  for (double t : {0.0, -3.5, 0.1, 1e6}) {
    ctx->SetTime(t);
    EXPECT_EQ(clock->get_output_port().Eval(*ctx)[0], t);
  }
  EXPECT_THAT(ErrorOf([] { MakeClock("bad name"); }), HasSubstr("bad name"));
}

TEST(Clock, IntegratesToHalfTheSquaredTime) {
  auto run = source_test::IntegrateSource(MakeClock("c"), OutputPortIndex(0), 3.0);
  EXPECT_NEAR(run.integral[0], 4.5, 1e-6);
}

TEST(Clock, RegistryBuildsATimeFunctionSource) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  auto block = registry.Make("clock", "c", {});
  ASSERT_NE(dynamic_cast<TimeFunctionSource*>(block.get()), nullptr);
  EXPECT_EQ(block->name(), "c");
  auto ctx = block->CreateDefaultContext();
  ctx->SetTime(2.25);
  EXPECT_EQ(block->get_output_port().Eval(*ctx)[0], 2.25);
  EXPECT_THAT(registry.Describe("clock"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("clock", "c", {{"size", {2}}}); }), HasSubstr("size"));
}

}  // namespace
}  // namespace blockwork
