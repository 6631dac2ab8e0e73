#include <blockwork/blocks/sources/ramp.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/time_function_source.h>

#include "blocks/block_test_util.h"
#include "blocks_sources/source_run.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

Vector At(const System& s, double t) {
  auto ctx = s.CreateDefaultContext();
  ctx->SetTime(t);
  return s.get_output_port().Eval(*ctx);
}

TEST(Ramp, IsFlatUntilTheStartTimeThenRisesWithTheSlope) {
  const double ts = 0.4321;
  Ramp ramp(Vec({2.0, -0.5}), ts, Vec({1.0, 3.0}), "ramp");
  EXPECT_EQ(ramp.size(), 2);
  EXPECT_EQ(ramp.num_input_ports(), 0);
  EXPECT_TRUE(ramp.get_output_port(ramp.y()).feedthrough().empty());
  EXPECT_EQ(At(ramp, -5.0), Vec({1.0, 3.0}));
  EXPECT_EQ(At(ramp, ts), Vec({1.0, 3.0}));
  for (double t : {0.5, 1.0, 7.25}) {
    const Vector y = At(ramp, t);
    EXPECT_DOUBLE_EQ(y[0], 1.0 + 2.0 * (t - ts)) << t;
    EXPECT_DOUBLE_EQ(y[1], 3.0 - 0.5 * (t - ts)) << t;
  }
  EXPECT_EQ(ramp.time_breakpoints(), std::vector<double>{ts});
  Ramp unit;  // Simulink's defaults: y = t from 0 on
  EXPECT_EQ(At(unit, -1.0)[0], 0.0);
  EXPECT_EQ(At(unit, 2.5)[0], 2.5);
  Ramp negative_start(1.0, -2.0, 0.0, 3, "r");
  EXPECT_EQ(At(negative_start, 0.0), Vec({2.0, 2.0, 2.0}));
}

TEST(Ramp, TheSolverLandsOnTheCorner) {
  const double ts = 0.4321, t_final = 2.0, slope = 3.0, y0 = 0.5;
  auto run = source_test::IntegrateSource(std::make_unique<Ramp>(Vec({slope}), ts, Vec({y0}), "ramp"),
                                          OutputPortIndex(0), t_final);
  EXPECT_LE(source_test::DistanceToNearest(run.step_times, ts), 1e-12);
  EXPECT_EQ(run.stats.breakpoints, 1);
  const double tau = t_final - ts;
  EXPECT_NEAR(run.integral[0], y0 * t_final + 0.5 * slope * tau * tau, 1e-6);
  // The same ramp without the breakpoint: no step lands on the corner.
  auto unmarked = std::make_unique<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([=](double t, VectorRef y) { y[0] = y0 + slope * std::max(0.0, t - ts); }),
      "f");
  auto free_run = source_test::IntegrateSource(std::move(unmarked), OutputPortIndex(0), t_final);
  EXPECT_GT(source_test::DistanceToNearest(free_run.step_times, ts), 1e-12);
}

TEST(Ramp, RejectsBadParameters) {
  EXPECT_THAT(ErrorOf([] { Ramp(Vector(0), 0.0, Vector(0), "r"); }),
              HasSubstr("Ramp 'r': parameter 'slope' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Ramp(Vec({1, 2}), 0.0, Vec({0}), "r"); }),
              HasSubstr("Ramp 'r': parameter 'initial_output' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([] { Ramp(Vec({INFINITY}), 0.0, Vec({0}), "r"); }),
              HasSubstr("Ramp 'r': parameter 'slope' is [inf]"));
  EXPECT_THAT(ErrorOf([] { Ramp(Vec({1}), 0.0, Vec({NAN}), "r"); }),
              HasSubstr("Ramp 'r': parameter 'initial_output' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Ramp(Vec({1}), NAN, Vec({0}), "r"); }),
              HasSubstr("Ramp 'r': parameter 'start_time' is nan"));
  EXPECT_THAT(ErrorOf([] { Ramp(1.0, 0.0, 0.0, -1, "r"); }),
              HasSubstr("Ramp 'r': parameter 'size' is -1; expected a size > 0"));
}

TEST(Ramp, RegistryBuildsItWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  auto block = registry.Make("ramp", "r", {{"slope", {2, 4}}, {"start_time", {1}}, {"initial_output", {-1}}});
  auto* ramp = dynamic_cast<Ramp*>(block.get());
  ASSERT_NE(ramp, nullptr);
  EXPECT_EQ(ramp->slope(), Vec({2, 4}));
  EXPECT_EQ(ramp->start_time(), 1.0);
  EXPECT_EQ(ramp->initial_output(), Vec({-1, -1}));
  EXPECT_EQ(At(*block, 2.0), Vec({1, 3}));
  EXPECT_EQ(registry.Make("ramp", "r", {{"size", {4}}})->get_output_port().size(), 4);
  EXPECT_THAT(registry.Describe("ramp"), HasSubstr("output y (size 1) reads no input"));
}

TEST(Ramp, EvaluationAllocatesNothing) {
  Ramp block(Vec({1.0, 2.0}), 0.5, Vec({3.0, 4.0}), "r");
  auto ctx = block.CreateDefaultContext();
  Vector y(2);
  for (double t : {0.0, 1.0}) {
    ctx->SetTime(t);
    EXPECT_EQ(test::CountAllocations([&] { block.CalcOutput(*ctx, block.y(), y); }), 0);
  }
}

}  // namespace
}  // namespace blockwork
