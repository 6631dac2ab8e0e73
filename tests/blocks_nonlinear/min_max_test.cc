#include <blockwork/blocks/nonlinear/min_max.h>

#include "nonlinear_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

TEST(MinMax, EntrywiseOverInputsOrOverTheEntriesOfOne) {
  MinMax mx(MinMaxFunction::kMax, 2, 3, "mx");
  ASSERT_EQ(mx.num_input_ports(), 3);
  EXPECT_EQ(mx.get_output_port().size(), 2);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(mx.get_output_port().HasDirectFeedthrough(mx.u(k)));
  auto ctx = mx.CreateDefaultContext();
  ctx->FixInputPortValue(mx.u(0), Vec({1.0, -5.0}));
  ctx->FixInputPortValue(mx.u(1), Vec({3.0, -7.0}));
  ctx->FixInputPortValue(mx.u(2), Vec({2.0, -6.0}));
  EXPECT_EQ(mx.get_output_port().Eval(*ctx), Vec({3.0, -5.0}));
  // The guard of entry 0 with leader 0 (u0 = 1): 1 - max(3, 2) < 0; the
  // handler hands the lead to the best other candidate.
  EXPECT_EQ(mx.CalcWitnessValue(*ctx, 0), -2.0);
  EXPECT_TRUE(mx.HandleWitness(*ctx, 0).succeeded());
  EXPECT_EQ(ctx->discrete_state()(0), 1.0);
  EXPECT_EQ(mx.CalcWitnessValue(*ctx, 0), 1.0);
  // The per-step publish re-anchors a leader that does not lead (entry 1: u0 leads).
  EXPECT_EQ(mx.CalcWitnessValue(*ctx, 1), 1.0);
  ctx->get_mutable_discrete_state()(1) = 1.0;
  EXPECT_EQ(mx.CalcWitnessValue(*ctx, 1), -2.0);
  EXPECT_TRUE(mx.Publish(*ctx).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0, 0.0}));
  EXPECT_TRUE(mx.Publish(*ctx).did_nothing());

  MinMax mn(MinMaxFunction::kMin, 3, 1, "mn");  // one input: a scalar over its entries
  EXPECT_EQ(mn.get_output_port().size(), 1);
  EXPECT_EQ(mn.witness_functions().size(), 1u);
  auto c1 = mn.CreateDefaultContext();
  c1->FixInputPortValue(mn.u(0), Vec({4.0, -1.0, 2.0}));
  EXPECT_EQ(mn.get_output_port().Eval(*c1), Vec({-1.0}));
  EXPECT_EQ(mn.CalcWitnessValue(*c1, 0), -(4.0 - (-1.0)));  // leader entry 0, best other -1, for min

  MinMax one(MinMaxFunction::kMax, 1, 1, "one");  // one candidate: nothing to switch
  EXPECT_TRUE(one.witness_functions().empty());
  EXPECT_EQ(one.num_discrete_states(), 0);
}

// max(sin t, cos t, 0.2) on [0, 8]: the lead passes cos → sin at π/4, sin → 0.2
// at π − asin 0.2, 0.2 → cos at 2π − acos 0.2, cos → sin at 9π/4. The other
// crossings (sin = 0.2 rising at asin 0.2, sin = cos at 5π/4) are not events.
struct MaxRun {
  std::vector<double> t;
  bool right{true};
  long witness_events{0};
};
MaxRun MaxOfThree(bool zc) {
  DiagramBuilder b("d");
  auto* s = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = std::sin(t); }), "s");
  auto* c = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = std::cos(t); }), "c");
  auto* k = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double, VectorRef y) { y(0) = 0.2; }), "k");
  auto* mx = b.AddSystem<MinMax>(MinMaxFunction::kMax, 1, 3, "mx", zc);
  b.Connect(s->get_output_port(), mx->get_input_port("u0"));
  b.Connect(c->get_output_port(), mx->get_input_port("u1"));
  b.Connect(k->get_output_port(), mx->get_input_port("u2"));
  auto d = b.Build();
  Simulator sim(*d, nonlinear_test::Tight());
  MaxRun run;
  sim.set_monitor([&](const Context& root) {
    const double t = root.time();
    run.t.push_back(t);
    const double y = mx->get_output_port().Eval(root.GetSubsystemContext(*mx))(0);
    run.right = run.right && y == std::max({std::sin(t), std::cos(t), 0.2});
    return MonitorStatus::Continue();
  });
  sim.AdvanceTo(8.0);
  run.witness_events = sim.stats().witness_events;
  return run;
}

TEST(MinMax, TheSolverLandsWhereTheLeadPassesAndNowhereElse) {
  const std::vector<double> switches = {M_PI / 4, M_PI - std::asin(0.2), 2 * M_PI - std::acos(0.2), 9 * M_PI / 4};
  const MaxRun on = MaxOfThree(true), off = MaxOfThree(false);
  for (double t : switches) EXPECT_LT(DistanceToNearest(on.t, t), 1e-8) << t;
  EXPECT_EQ(on.witness_events, 4);
  EXPECT_TRUE(on.right);
  for (double t : switches) EXPECT_GT(DistanceToNearest(off.t, t), 1e-4) << t;
  EXPECT_EQ(off.witness_events, 0);
  EXPECT_TRUE(off.right);
}

TEST(MinMax, TheMinOverTheEntriesOfOneInput) {
  // min(sin t, cos t, 0.2) on [0, 8]: sin → 0.2 at asin 0.2, 0.2 → cos at
  // acos 0.2, cos → sin at 5π/4, sin → 0.2 at 2π + asin 0.2, 0.2 → cos at 2π + acos 0.2.
  const std::vector<double> switches = {std::asin(0.2), std::acos(0.2), 5 * M_PI / 4, 2 * M_PI + std::asin(0.2),
                                        2 * M_PI + std::acos(0.2)};
  auto f = [](double t, VectorRef u) { u << std::sin(t), std::cos(t), 0.2; };
  const auto run = nonlinear_test::Drive(std::make_unique<MinMax>(MinMaxFunction::kMin, 3, 1, "mn"), 3, f, 8.0);
  for (double t : switches) EXPECT_LT(DistanceToNearest(run.t, t), 1e-8) << t;
  EXPECT_EQ(run.stats.witness_events, 5);
  for (std::size_t k = 0; k < run.t.size(); ++k)
    EXPECT_EQ(run.y[k](0), std::min({std::sin(run.t[k]), std::cos(run.t[k]), 0.2})) << run.t[k];
}

TEST(MinMax, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { MinMaxFunctionFromString("maximum", "mm"); }),
              HasSubstr("MinMax 'mm': parameter 'function' is 'maximum'; expected one of 'min', 'max'"));
  EXPECT_EQ(MinMaxFunctionFromString("min"), MinMaxFunction::kMin);
  EXPECT_THAT(ErrorOf([] { MinMax(MinMaxFunction::kMax, 2, 0, "mm"); }),
              HasSubstr("MinMax 'mm': parameter 'num_inputs' is 0"));
  EXPECT_THAT(ErrorOf([] { MinMax(MinMaxFunction::kMax, 0, 2, "mm"); }),
              HasSubstr("MinMax 'mm': parameter 'size' is 0"));
}

TEST(MinMax, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("min_max", "mm", {{"size", {2}}, {"num_inputs", {3}}, {"zero_crossings", {0}}},
                       {{"function", "min"}});
  const auto& mm = dynamic_cast<const MinMax&>(*made);
  EXPECT_EQ(mm.num_inputs(), 3);
  EXPECT_EQ(mm.get_input_port("u2").size(), 2);
  EXPECT_EQ(mm.get_output_port("y").size(), 2);
  EXPECT_EQ(mm.function(), MinMaxFunction::kMin);
  EXPECT_FALSE(mm.zero_crossings());
  EXPECT_TRUE(mm.witness_functions().empty());
  EXPECT_EQ(mm.num_discrete_states(), 0);
  auto one = reg.Make("min_max", "mm", {{"size", {4}}, {"num_inputs", {1}}}, {{"function", "max"}});
  EXPECT_EQ(one->get_output_port("y").size(), 1);
  EXPECT_THAT(ErrorOf([&] { reg.Make("min_max", "mm", {{"size", {1}}}, {{"function", "mean"}}); }),
              HasSubstr("parameter 'function' is 'mean'; expected one of 'min', 'max'"));
  EXPECT_THAT(reg.Describe("min_max"), HasSubstr("output y (size 1) reads u0, u1"));
}

}  // namespace
}  // namespace blockwork
