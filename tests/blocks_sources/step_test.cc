#include <blockwork/blocks/sources/step.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/time_function_source.h>

#include "blocks/block_test_util.h"
#include "blocks_sources/source_run.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

Vector At(const System& s, double t, OutputPortIndex port = OutputPortIndex(0)) {
  auto ctx = s.CreateDefaultContext();
  ctx->SetTime(t);
  return s.get_output_port(port).Eval(*ctx);
}

TEST(Step, IsInitialBeforeAndFinalFromTheStepTimeOn) {
  const double ts = 0.7313;
  Step step(ts, Vec({1.0, -2.0}), Vec({3.0, 5.0}), "step");
  EXPECT_EQ(step.size(), 2);
  EXPECT_EQ(step.num_input_ports(), 0);
  EXPECT_TRUE(step.get_output_port(step.y()).feedthrough().empty());
  EXPECT_EQ(At(step, -10.0), Vec({1.0, -2.0}));
  EXPECT_EQ(At(step, std::nextafter(ts, 0.0)), Vec({1.0, -2.0}));
  EXPECT_EQ(At(step, ts), Vec({3.0, 5.0}));  // right-continuous
  EXPECT_EQ(At(step, 100.0), Vec({3.0, 5.0}));
  EXPECT_EQ(step.time_breakpoints(), std::vector<double>{ts});
}

TEST(Step, ScalarFormRepeatsTheValuesAndHasSimulinksDefaults) {
  Step step;
  EXPECT_EQ(step.step_time(), 1.0);
  EXPECT_EQ(At(step, 0.999), Vec({0.0}));
  EXPECT_EQ(At(step, 1.0), Vec({1.0}));
  Step three(-0.5, 2.0, 4.0, 3, "three");
  EXPECT_EQ(At(three, -1.0), Vec({2.0, 2.0, 2.0}));
  EXPECT_EQ(At(three, 0.0), Vec({4.0, 4.0, 4.0}));
}

TEST(Step, TheSolverLandsOnTheStepTime) {
  const double ts = 0.7313, t_final = 2.0;
  auto run = source_test::IntegrateSource(std::make_unique<Step>(ts, Vec({1.0}), Vec({-3.0}), "step"),
                                          OutputPortIndex(0), t_final);
  EXPECT_LE(source_test::DistanceToNearest(run.step_times, ts), 1e-12);
  EXPECT_EQ(run.stats.breakpoints, 1);
  // x = t before ts, then falls with slope -3.
  EXPECT_NEAR(run.integral[0], ts - 3.0 * (t_final - ts), 1e-6);

  // The same step as a time function without the breakpoint: no step lands there, so the check above can fail.
  auto unmarked = std::make_unique<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([ts](double t, VectorRef y) { y[0] = t < ts ? 1.0 : -3.0; }), "f");
  auto free_run = source_test::IntegrateSource(std::move(unmarked), OutputPortIndex(0), t_final);
  EXPECT_GT(source_test::DistanceToNearest(free_run.step_times, ts), 1e-12);
}

TEST(Step, RejectsBadParameters) {
  EXPECT_THAT(ErrorOf([] { Step(1.0, Vector(0), Vector(0), "s"); }),
              HasSubstr("Step 's': parameter 'initial_value' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Step(1.0, Vec({1, 2}), Vec({1}), "s"); }),
              HasSubstr("Step 's': parameter 'final_value' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([] { Step(1.0, Vec({NAN}), Vec({1}), "s"); }),
              HasSubstr("Step 's': parameter 'initial_value' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Step(1.0, Vec({0}), Vec({INFINITY}), "s"); }),
              HasSubstr("Step 's': parameter 'final_value' is [inf]"));
  EXPECT_THAT(ErrorOf([] { Step(INFINITY, Vec({0}), Vec({1}), "s"); }),
              HasSubstr("Step 's': parameter 'step_time' is inf"));
  EXPECT_THAT(ErrorOf([] { Step(1.0, 0.0, 1.0, 0, "s"); }),
              HasSubstr("Step 's': parameter 'size' is 0; expected a size > 0"));
}

TEST(Step, RegistryBuildsItWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  auto block = registry.Make("step", "s", {{"step_time", {0.25}}, {"initial_value", {1, 2}}, {"final_value", {7}}});
  auto* step = dynamic_cast<Step*>(block.get());
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->step_time(), 0.25);
  EXPECT_EQ(step->initial_value(), Vec({1, 2}));
  EXPECT_EQ(step->final_value(), Vec({7, 7}));
  EXPECT_EQ(step->num_input_ports(), 0);
  EXPECT_EQ(step->get_output_port(step->y()).name(), "y");
  auto sized = registry.Make("step", "s", {{"size", {3}}});
  EXPECT_EQ(At(*sized, 1.0), Vec({1, 1, 1}));
  EXPECT_THAT(registry.Describe("step"), HasSubstr("output y (size 1) reads no input"));
  for (double size : {-1.0, 0.0, 1048577.0})  // a named error before anything that size is allocated
    EXPECT_THAT(ErrorOf([&] { registry.Make("step", "s", {{"size", {size}}}); }),
                HasSubstr("MakeBlock('step', 's'): parameter 'size' is "));
  EXPECT_THAT(ErrorOf([&] { registry.Make("step", "s", {{"initial_value", {1, 2}}, {"final_value", {1, 2, 3}}}); }),
              HasSubstr("parameter 'initial_value'"));
}

TEST(Step, EvaluationAllocatesNothing) {
  Step block(0.5, Vec({1.0, 2.0}), Vec({3.0, 4.0}), "s");
  auto ctx = block.CreateDefaultContext();
  Vector y(2);
  for (double t : {0.0, 0.5, 1.0}) {
    ctx->SetTime(t);
    EXPECT_EQ(test::CountAllocations([&] { block.CalcOutput(*ctx, block.y(), y); }), 0);
  }
}

}  // namespace
}  // namespace blockwork
