#include <blockwork/blocks/lookup/lookup_table_2d.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/time_function_source.h>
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

// Rows u0 in {0, 1, 3}, columns u1 in {-1, 0, 2, 5}.
Vector Rows() { return Vec({0.0, 1.0, 3.0}); }
Vector Cols() { return Vec({-1.0, 0.0, 2.0, 5.0}); }
Matrix Table() {
  Matrix t(3, 4);
  t << 1.0, 2.0, 0.5, 4.0,  //
      3.0, -1.0, 2.0, 0.0,  //
      7.0, 6.0, 5.0, 8.0;
  return t;
}

double Eval2D(const LookupTable2D& table, double u0, double u1) {
  auto ctx = table.CreateDefaultContext();
  ctx->FixInputPortValue(table.u0(), Vec({u0}));
  ctx->FixInputPortValue(table.u1(), Vec({u1}));
  return table.get_output_port().Eval(*ctx)[0];
}

TEST(LookupTable2D, ExactAtTheGridPoints) {
  LookupTable2D table(Rows(), Cols(), Table(), "t");
  EXPECT_TRUE(table.get_output_port().HasDirectFeedthrough(table.u0()));
  EXPECT_TRUE(table.get_output_port().HasDirectFeedthrough(table.u1()));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(Eval2D(table, Rows()[i], Cols()[j]), Table()(i, j)) << i << ", " << j;
}

TEST(LookupTable2D, BilinearInsideACellByHand) {
  LookupTable2D table(Rows(), Cols(), Table(), "t");
  // Cell rows [1, 3] x cols [0, 2] at (2, 0.5): s = 0.5, t = 0.25:
  //   0.5*0.75*(-1) + 0.5*0.25*2 + 0.5*0.75*6 + 0.5*0.25*5 = 2.75.
  EXPECT_DOUBLE_EQ(Eval2D(table, 2.0, 0.5), 2.75);
  // Cell rows [0, 1] x cols [-1, 0] at (0.25, -0.5): s = 0.25, t = 0.5:
  //   0.75*0.5*1 + 0.75*0.5*2 + 0.25*0.5*3 + 0.25*0.5*(-1) = 1.375.
  EXPECT_DOUBLE_EQ(Eval2D(table, 0.25, -0.5), 1.375);
  // On a grid line: linear along the other input, (1, 1) -> (-1 + 2) / 2.
  EXPECT_DOUBLE_EQ(Eval2D(table, 1.0, 1.0), 0.5);
  auto ctx = table.CreateDefaultContext();
  ctx->FixInputPortValue(table.u0(), Vec({2.0}));
  ctx->FixInputPortValue(table.u1(), Vec({0.5}));
  Vector y(1);
  EXPECT_EQ(test::CountAllocations([&] { table.CalcOutput(*ctx, table.y(), y); }), 0);
}

TEST(LookupTable2D, ClampsOrExtrapolates) {
  LookupTable2D clamp(Rows(), Cols(), Table(), "t");
  EXPECT_EQ(Eval2D(clamp, -2.0, -7.0), 1.0);   // below both: the corner T(0, 0)
  EXPECT_EQ(Eval2D(clamp, 10.0, 9.0), 8.0);    // above both: T(2, 3)
  EXPECT_DOUBLE_EQ(Eval2D(clamp, 2.0, 9.0), 4.0);  // u1 held at 5: (0 + 8) / 2
  LookupTableOptions options;
  options.out_of_range = LookupOutOfRange::kExtrapolate;
  LookupTable2D extra(Rows(), Cols(), Table(), "t", options);
  // u0 = 5 (s = 2 on the cell [1, 3]), u1 = -1: 3 + 2 * (7 - 3) = 11.
  EXPECT_DOUBLE_EQ(Eval2D(extra, 5.0, -1.0), 11.0);
  // u0 = -1 (s = -1 on [0, 1]), u1 = 6 (t = 4/3 on [2, 5]):
  //   (1-s)(1-t) 0.5 + (1-s) t 4 + s (1-t) 2 + s t 0 = 2*(-1/3)*0.5 + 2*(4/3)*4 + (-1)*(-1/3)*2.
  EXPECT_NEAR(Eval2D(extra, -1.0, 6.0), -1.0 / 3.0 + 32.0 / 3.0 + 2.0 / 3.0, 1e-14);
}

TEST(LookupTable2D, WitnessesOnTheGridLines) {
  LookupTable2D clamp(Rows(), Cols(), Table(), "t");
  ASSERT_EQ(clamp.witness_functions().size(), 7u);  // 3 row lines + 4 column lines
  EXPECT_EQ(clamp.witness_functions()[0].name, "u0_breakpoint0");
  EXPECT_EQ(clamp.witness_functions()[3].name, "u1_breakpoint0");
  EXPECT_EQ(clamp.witness_functions()[3].inputs, std::vector<InputPortIndex>{clamp.u1()});
  auto ctx = clamp.CreateDefaultContext();
  ctx->FixInputPortValue(clamp.u0(), Vec({2.0}));
  ctx->FixInputPortValue(clamp.u1(), Vec({0.5}));
  EXPECT_EQ(clamp.CalcWitnessValue(*ctx, 1), 1.0);   // u0 - 1
  EXPECT_EQ(clamp.CalcWitnessValue(*ctx, 5), -1.5);  // u1 - 2
  LookupTableOptions options;
  options.out_of_range = LookupOutOfRange::kExtrapolate;
  LookupTable2D extra(Rows(), Cols(), Table(), "t", options);
  ASSERT_EQ(extra.witness_functions().size(), 3u);  // interior lines: u0 = 1, u1 = 0, u1 = 2
  EXPECT_EQ(extra.witness_functions()[0].name, "u0_breakpoint1");
  EXPECT_EQ(extra.witness_functions()[2].name, "u1_breakpoint2");
  options.zero_crossings = false;
  EXPECT_TRUE(LookupTable2D(Rows(), Cols(), Table(), "t", options).witness_functions().empty());
}

// The integrator steps of dx/dt = y(u0(t), u1(t)) with u0 = 0.2 + t, u1 = 2.5 - 1.5 t
// over [0, 3] (sources declare no breakpoints: only witnesses stop on the lines).
std::vector<double> StepTimes(bool zero_crossings) {
  LookupTableOptions options;
  options.zero_crossings = zero_crossings;
  DiagramBuilder b("d");
  auto* u0 = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y[0] = 0.2 + t; }, "u0");
  auto* u1 = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y[0] = 2.5 - 1.5 * t; }, "u1");
  auto* table = b.AddSystem<LookupTable2D>(Rows(), Cols(), Table(), "table", options);
  auto* x = b.AddSystem<Integrator>(1, "x");
  b.Connect(u0->get_output_port(), table->get_input_port(table->u0()));
  b.Connect(u1->get_output_port(), table->get_input_port(table->u1()));
  b.Connect(table->get_output_port(), x->get_input_port());
  auto d = b.Build();
  Simulator sim(*d);
  std::vector<double> times;
  test::RecordStepTimes(sim, times);
  sim.AdvanceTo(3.0);
  return times;
}


TEST(LookupTable2D, ZeroCrossingsLandAStepOnEachGridLine) {
  // u0 = 0.2 + t crosses 1 at t = 0.8 and 3 at t = 2.8; u1 = 2.5 - 1.5 t
  // crosses 2 at t = 1/3, 0 at t = 5/3 and -1 at t = 7/3.
  const std::vector<double> crossings = {1.0 / 3.0, 0.8, 5.0 / 3.0, 7.0 / 3.0, 2.8};
  const std::vector<double> with = StepTimes(true);
  for (double t : crossings) EXPECT_LT(test::DistanceToNearest(with, t), 1e-8) << "crossing at t = " << t;
  const std::vector<double> without = StepTimes(false);
  int landed = 0;
  for (double t : crossings) landed += test::DistanceToNearest(without, t) < 1e-8;
  EXPECT_LT(landed, static_cast<int>(crossings.size()));
}

TEST(LookupTable2D, RejectsBadShapesAndValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ErrorOf([] { LookupTable2D(Rows(), Cols(), Matrix::Zero(4, 3), "t"); }),
              HasSubstr("LookupTable2D 't': parameter 'table' is of shape 4x3; expected shape 3x4 (rows: "
                        "breakpoints0, columns: breakpoints1)"));
  EXPECT_THAT(ErrorOf([] { LookupTable2D(Vec({0.0}), Cols(), Matrix::Zero(1, 4), "t"); }),
              HasSubstr("LookupTable2D 't': parameter 'breakpoints0' is [0]; expected at least 2 breakpoints"));
  EXPECT_THAT(ErrorOf([] { LookupTable2D(Rows(), Vec({0.0, -1.0}), Matrix::Zero(3, 2), "t"); }),
              HasSubstr("LookupTable2D 't': parameter 'breakpoints1' is [0, -1]; expected strictly increasing"));
  EXPECT_THAT(ErrorOf([&] { LookupTable2D(Vec({0.0, nan}), Cols(), Matrix::Zero(2, 4), "t"); }),
              HasSubstr("LookupTable2D 't': parameter 'breakpoints0' is [0, nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([&] {
                Matrix t = Table();
                t(1, 2) = nan;
                LookupTable2D(Rows(), Cols(), t, "t");
              }),
              HasSubstr("LookupTable2D 't': parameter 'table' is a matrix with table(1, 2) = nan; expected every "
                        "entry finite"));
}

TEST(LookupTable2D, RegistryBuildsItWithEveryParameter) {
  BlockRegistry r;
  internal::RegisterLookupBlocks(r);
  auto block = r.Make("lookup_table_2d", "t",
                      {{"breakpoints0", {0.0, 1.0, 3.0}},
                       {"breakpoints1", {-1.0, 0.0, 2.0, 5.0}},
                       {"table", MatrixParameter(Table())},
                       {"zero_crossings", {0}}},
                      {{"out_of_range", "extrapolate"}});
  const auto* t = dynamic_cast<const LookupTable2D*>(block.get());
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->breakpoints0(), Rows());
  EXPECT_EQ(t->breakpoints1(), Cols());
  EXPECT_EQ(t->table(), Table());
  EXPECT_EQ(t->out_of_range(), LookupOutOfRange::kExtrapolate);
  EXPECT_FALSE(t->zero_crossings());
  EXPECT_EQ(t->num_input_ports(), 2);
  EXPECT_EQ(t->get_input_port("u0").size(), 1);
  EXPECT_EQ(t->get_input_port("u1").size(), 1);
  // The registry's table is row-major: row 1 is {3, -1, 2, 0}.
  EXPECT_DOUBLE_EQ(Eval2D(*t, 1.0, 0.0), -1.0);
  auto defaults = r.Make("lookup_table_2d", "d",
                         {{"breakpoints0", {0.0, 1.0}}, {"breakpoints1", {0.0, 1.0}},
                          {"table", {2, 2, 0.0, 1.0, 1.0, 2.0}}});
  const auto* d = dynamic_cast<const LookupTable2D*>(defaults.get());
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->out_of_range(), LookupOutOfRange::kClamp);
  EXPECT_TRUE(d->zero_crossings());
  EXPECT_THAT(ErrorOf([&] {
                r.Make("lookup_table_2d", "x", {{"breakpoints0", {0.0, 1.0}}, {"breakpoints1", {0.0, 1.0}},
                                                {"table", {1, 2, 0.0, 1.0}}});
              }),
              HasSubstr("LookupTable2D 'x': parameter 'table' is of shape 1x2; expected shape 2x2"));
  const std::string describe = r.Describe("lookup_table_2d");
  EXPECT_THAT(describe, HasSubstr("input u0 (size 1)"));
  EXPECT_THAT(describe, HasSubstr("input u1 (size 1)"));
  EXPECT_TRUE(BlockRegistry::WithPrimitiveBlocks().Has("lookup_table_2d"));
}

}  // namespace
}  // namespace blockwork
