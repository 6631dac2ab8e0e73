#include <blockwork/blocks/lookup/lookup_table_1d.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "blocks/block_test_util.h"
#include "support/allocation_counter.h"
#include "support/step_times.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

double Eval1D(const LookupTable1D& table, double u) {
  auto ctx = table.CreateDefaultContext();
  ctx->FixInputPortValue(table.u(), Vec({u}));
  return table.get_output_port().Eval(*ctx)[0];
}

TEST(LookupTable1D, InterpolatesAndClamps) {
  // (0, 1), (1, 3), (3, 2), (4, 6).
  LookupTable1D table(Vec({0.0, 1.0, 3.0, 4.0}), Vec({1.0, 3.0, 2.0, 6.0}), "table");
  EXPECT_TRUE(table.get_output_port().HasDirectFeedthrough(table.u()));
  EXPECT_EQ(table.out_of_range(), LookupOutOfRange::kClamp);
  EXPECT_EQ(Eval1D(table, 0.0), 1.0);  // exactly the values at the breakpoints
  EXPECT_EQ(Eval1D(table, 1.0), 3.0);
  EXPECT_EQ(Eval1D(table, 3.0), 2.0);
  EXPECT_EQ(Eval1D(table, 4.0), 6.0);
  EXPECT_DOUBLE_EQ(Eval1D(table, 0.25), 1.5);
  EXPECT_DOUBLE_EQ(Eval1D(table, 2.0), 2.5);
  EXPECT_DOUBLE_EQ(Eval1D(table, 3.75), 5.0);
  EXPECT_EQ(Eval1D(table, -5.0), 1.0);  // clamped
  EXPECT_EQ(Eval1D(table, 9.0), 6.0);
}

TEST(LookupTable1D, ExtrapolatesTheEndSegments) {
  LookupTableOptions options;
  options.out_of_range = LookupOutOfRange::kExtrapolate;
  LookupTable1D table(Vec({0.0, 1.0, 3.0, 4.0}), Vec({1.0, 3.0, 2.0, 6.0}), "table", options);
  EXPECT_DOUBLE_EQ(Eval1D(table, -1.0), -1.0);  // slope 2 before 0
  EXPECT_DOUBLE_EQ(Eval1D(table, 5.5), 12.0);   // slope 4 after 4
  EXPECT_EQ(Eval1D(table, 4.0), 6.0);
  EXPECT_DOUBLE_EQ(Eval1D(table, 2.0), 2.5);
}

TEST(LookupTable1D, AppliesTheTableToEachEntry) {
  LookupTable1D table(Vec({-1.0, 1.0}), Vec({-2.0, 2.0}), "table", {}, 3);
  EXPECT_EQ(table.size(), 3);
  auto ctx = table.CreateDefaultContext();
  ctx->FixInputPortValue(table.u(), Vec({-4.0, 0.25, 0.5}));
  EXPECT_EQ(table.get_output_port().Eval(*ctx), Vec({-2.0, 0.5, 1.0}));
  Vector y(3);
  EXPECT_EQ(test::CountAllocations([&] { table.CalcOutput(*ctx, table.y(), y); }), 0);
  // One witness per entry per breakpoint (both ends: clamp).
  EXPECT_EQ(table.witness_functions().size(), 6u);
  EXPECT_EQ(table.witness_functions()[3].name, "u1_breakpoint1");
  EXPECT_TRUE(table.witness_functions()[3].reads_declared);
  EXPECT_EQ(table.CalcWitnessValue(*ctx, 3), 0.25 - 1.0);
}

TEST(LookupTable1D, WitnessesOnlyWhereTheSlopeJumps) {
  const Vector b = Vec({0.0, 1.0, 2.0, 3.0});
  EXPECT_EQ(LookupTable1D(b, b, "t").witness_functions().size(), 4u);  // clamp: the ends too
  LookupTableOptions extrapolate;
  extrapolate.out_of_range = LookupOutOfRange::kExtrapolate;
  LookupTable1D inner(b, b, "t", extrapolate);
  ASSERT_EQ(inner.witness_functions().size(), 2u);  // the interior ones
  EXPECT_EQ(inner.witness_functions()[0].name, "u0_breakpoint1");
  EXPECT_EQ(inner.witness_functions()[1].name, "u0_breakpoint2");
  EXPECT_EQ(inner.witness_functions()[0].direction, CrossingDirection::kBoth);
  LookupTableOptions off;
  off.zero_crossings = false;
  EXPECT_TRUE(LookupTable1D(b, b, "t", off).witness_functions().empty());
}

// The step times of u = 0.3 + 1.7 t (an integrator of a constant) through
// the table, over [0, 4], with the given zero_crossings option.
std::vector<double> StepTimes(bool zero_crossings) {
  LookupTableOptions options;
  options.zero_crossings = zero_crossings;
  DiagramBuilder b("d");
  auto* slope = b.AddSystem<Constant>(1.7, "slope");
  auto* ramp = b.AddSystem<Integrator>(Vec({0.3}), "ramp");
  auto* table = b.AddSystem<LookupTable1D>(Vec({0.0, 1.0, 2.5, 4.0, 6.5}), Vec({0.0, 2.0, -1.0, 3.0, 3.5}), "table",
                                           options);
  b.Connect(slope->get_output_port(), ramp->get_input_port());
  b.Connect(ramp->get_output_port(), table->get_input_port());
  b.ExportOutput(table->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  std::vector<double> times;
  test::RecordStepTimes(sim, times);
  sim.AdvanceTo(4.0);
  return times;
}


TEST(LookupTable1D, ZeroCrossingsLandAStepOnEachBreakpoint) {
  // u = 0.3 + 1.7 t crosses 1, 2.5, 4 and 6.5 at t = (b - 0.3) / 1.7.
  const std::vector<double> crossings = {0.7 / 1.7, 2.2 / 1.7, 3.7 / 1.7, 6.2 / 1.7};
  const std::vector<double> with = StepTimes(true);
  for (double t : crossings) EXPECT_LT(test::DistanceToNearest(with, t), 1e-8) << "crossing at t = " << t;
  // Without witnesses the (linear) ramp is integrated in a few long steps
  // that land nowhere near the corners.
  const std::vector<double> without = StepTimes(false);
  for (double t : crossings) EXPECT_GT(test::DistanceToNearest(without, t), 1e-6) << "crossing at t = " << t;
}

TEST(LookupTable1D, InputStartingOrStayingOnABreakpointSimulates) {
  // A guard that starts at zero (u = t from breakpoint 0) or stays zero (u
  // = 1 on breakpoint 1) is no crossing to chase: the run goes through.
  DiagramBuilder b("d");
  auto* one = b.AddSystem<Constant>(1.0, "one");
  auto* ramp = b.AddSystem<Integrator>(Vec({0.0}), "ramp");
  auto* moving = b.AddSystem<LookupTable1D>(Vec({0.0, 1.0, 2.0}), Vec({0.0, 1.0, 0.0}), "moving");
  auto* resting = b.AddSystem<LookupTable1D>(Vec({0.0, 1.0, 2.0}), Vec({0.0, 1.0, 0.0}), "resting");
  auto* x = b.AddSystem<Integrator>(Vec({0.0}), "x");
  b.Connect(one->get_output_port(), ramp->get_input_port());
  b.Connect(ramp->get_output_port(), moving->get_input_port());
  b.Connect(one->get_output_port(), resting->get_input_port());
  b.Connect(moving->get_output_port(), x->get_input_port());
  b.ExportOutput(x->get_output_port(), "x");
  b.ExportOutput(resting->get_output_port(), "r");
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  sim.AdvanceTo(1.5);
  // x = integral of the hat function of t: 0.5 up to t = 1, then 0.5 + (t - 1) - (t - 1)^2 / 2.
  EXPECT_NEAR(d->get_output_port("x").Eval(sim.get_context())[0], 0.5 + 0.5 - 0.125, 1e-8);
  EXPECT_EQ(d->get_output_port("r").Eval(sim.get_context())[0], 1.0);
}

TEST(LookupTable1D, RejectsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({1.0}), Vec({1.0}), "t"); }),
              HasSubstr("LookupTable1D 't': parameter 'breakpoints' is [1]; expected at least 2 breakpoints"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vector(), Vector(), "t"); }),
              HasSubstr("LookupTable1D 't': parameter 'breakpoints' is empty; expected at least 2 breakpoints"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({0.0, 1.0, 1.0}), Vec({1.0, 2.0, 3.0}), "t"); }),
              HasSubstr("LookupTable1D 't': parameter 'breakpoints' is [0, 1, 1]; expected strictly increasing "
                        "entries, but entry 2 = 1 <= entry 1 = 1"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({0.0, 2.0, 1.0}), Vec({1.0, 2.0, 3.0}), "t"); }),
              HasSubstr("entry 2 = 1 <= entry 1 = 2"));
  EXPECT_THAT(ErrorOf([&] { LookupTable1D(Vec({0.0, nan}), Vec({1.0, 2.0}), "t"); }),
              HasSubstr("LookupTable1D 't': parameter 'breakpoints' is [0, nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({0.0, 1.0}), Vec({1.0, 2.0, 3.0}), "t"); }),
              HasSubstr("LookupTable1D 't': parameter 'values' is of size 3; expected size 2"));
  EXPECT_THAT(ErrorOf([] {
                LookupTable1D(Vec({0.0, 1.0}), Vec({1.0, std::numeric_limits<double>::infinity()}), "t");
              }),
              HasSubstr("LookupTable1D 't': parameter 'values' is [1, inf]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({0.0, 1.0}), Vec({1.0, 2.0}), "t", {}, 0); }),
              HasSubstr("LookupTable1D 't': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { LookupTable1D(Vec({0.0, 1.0}), Vec({1.0, 2.0}), "t", {}, 1 << 20); }),
              HasSubstr("LookupTable1D 't': parameter 'zero_crossings' is on with 2097152 witnesses"));
}

TEST(LookupTable1D, RegistryBuildsItWithEveryParameter) {
  BlockRegistry r;
  internal::RegisterLookupBlocks(r);
  auto block = r.Make("lookup_table_1d", "t",
                      {{"breakpoints", {0.0, 1.0, 3.0}}, {"values", {1.0, 3.0, 2.0}}, {"size", {2}},
                       {"zero_crossings", {0}}},
                      {{"out_of_range", "extrapolate"}});
  const auto* t = dynamic_cast<const LookupTable1D*>(block.get());
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->breakpoints(), Vec({0.0, 1.0, 3.0}));
  EXPECT_EQ(t->values(), Vec({1.0, 3.0, 2.0}));
  EXPECT_EQ(t->size(), 2);
  EXPECT_EQ(t->out_of_range(), LookupOutOfRange::kExtrapolate);
  EXPECT_FALSE(t->zero_crossings());
  EXPECT_TRUE(t->witness_functions().empty());
  auto defaults = r.Make("lookup_table_1d", "d", {{"breakpoints", {0.0, 1.0}}, {"values", {1.0, 3.0}}},
                         {{"out_of_range", "clamp"}});
  const auto* d = dynamic_cast<const LookupTable1D*>(defaults.get());
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->out_of_range(), LookupOutOfRange::kClamp);
  EXPECT_TRUE(d->zero_crossings());
  EXPECT_EQ(d->size(), 1);
  EXPECT_EQ(d->witness_functions().size(), 2u);
  EXPECT_THAT(ErrorOf([&] {
                r.Make("lookup_table_1d", "x", {{"breakpoints", {0.0, 1.0}}, {"values", {1.0, 3.0}}},
                       {{"out_of_range", "wrap"}});
              }),
              HasSubstr("parameter 'out_of_range' is \"wrap\"; valid values: \"clamp\", \"extrapolate\""));
  EXPECT_THAT(r.Describe("lookup_table_1d"), HasSubstr("output y (size 1) reads u"));
  EXPECT_TRUE(BlockRegistry::WithPrimitiveBlocks().Has("lookup_table_1d"));
}

}  // namespace
}  // namespace blockwork
