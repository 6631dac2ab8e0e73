#include <blockwork/blocks/nonlinear/switch.h>

#include <blockwork/blocks/constant.h>

#include "nonlinear_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using nonlinear_test::ErrorOf;
using nonlinear_test::DistanceToNearest;
using nonlinear_test::Vec;
using ::testing::HasSubstr;

Switch::Options With(SwitchCriterion criterion, double threshold, int control_size = 1, bool zc = true) {
  Switch::Options o;
  o.criterion = criterion;
  o.threshold = threshold;
  o.control_size = control_size;
  o.zero_crossings = zc;
  return o;
}

TEST(Switch, EachCriterionPicksU0OrU1) {
  struct Case {
    SwitchCriterion criterion;
    double control;
    bool passes_u0;
  };
  const std::vector<Case> cases = {
      {SwitchCriterion::kGreaterOrEqual, 0.5, true},  {SwitchCriterion::kGreaterOrEqual, 0.4, false},
      {SwitchCriterion::kGreaterOrEqual, 0.6, true},  {SwitchCriterion::kGreater, 0.5, false},
      {SwitchCriterion::kGreater, 0.6, true},         {SwitchCriterion::kNotZero, 0.0, false},
      {SwitchCriterion::kNotZero, -1e-300, true},     {SwitchCriterion::kNotZero, 0.5, true},
  };
  for (const Case& c : cases) {
    Switch s(2, "sw", With(c.criterion, 0.5));
    for (InputPortIndex in : {s.u0(), s.control(), s.u1()})
      EXPECT_TRUE(s.get_output_port().HasDirectFeedthrough(in));
    auto ctx = s.CreateDefaultContext();
    ctx->FixInputPortValue(s.u0(), Vec({1.0, 2.0}));
    ctx->FixInputPortValue(s.control(), Vec({c.control}));
    ctx->FixInputPortValue(s.u1(), Vec({-1.0, -2.0}));
    EXPECT_EQ(s.get_output_port().Eval(*ctx), c.passes_u0 ? Vec({1.0, 2.0}) : Vec({-1.0, -2.0}))
        << to_string(c.criterion) << " " << c.control;
    // The guard: control - threshold, or the control for "u2 != 0".
    EXPECT_EQ(s.CalcWitnessValue(*ctx, 0), c.control - (c.criterion == SwitchCriterion::kNotZero ? 0.0 : 0.5));
  }
  // A control per entry.
  Switch s(2, "sw", With(SwitchCriterion::kGreater, 0.0, 2));
  EXPECT_EQ(s.get_input_port("control").size(), 2);
  EXPECT_EQ(s.witness_functions().size(), 2u);
  auto ctx = s.CreateDefaultContext();
  ctx->FixInputPortValue(s.u0(), Vec({1.0, 2.0}));
  ctx->FixInputPortValue(s.control(), Vec({1.0, -1.0}));
  ctx->FixInputPortValue(s.u1(), Vec({-1.0, -2.0}));
  EXPECT_EQ(s.get_output_port().Eval(*ctx), Vec({1.0, -2.0}));
}

// u0 = sin t, u1 = 5, control = 0.7 t - 1.3 against 0.2: u0 from t = 1.5/0.7 on.
struct SwitchRun {
  std::vector<double> t;
  bool right{true};
  long witness_events{0};
};
SwitchRun SwitchRamp(bool zc) {
  DiagramBuilder b("d");
  auto* u0 = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = std::sin(t); }), "u0");
  auto* control = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = 0.7 * t - 1.3; }), "control");
  auto* u1 = b.AddSystem<Constant>(Vec({5.0}), "u1");
  auto* sw = b.AddSystem<Switch>(1, "sw", With(SwitchCriterion::kGreaterOrEqual, 0.2, 1, zc));
  b.Connect(u0->get_output_port(), sw->get_input_port("u0"));
  b.Connect(control->get_output_port(), sw->get_input_port("control"));
  b.Connect(u1->get_output_port(), sw->get_input_port("u1"));
  auto d = b.Build();
  Simulator sim(*d, nonlinear_test::Tight());
  SwitchRun run;
  sim.set_monitor([&](const Context& root) {
    const double t = root.time();
    run.t.push_back(t);
    const double y = sw->get_output_port().Eval(root.GetSubsystemContext(*sw))(0);
    run.right = run.right && y == (0.7 * t - 1.3 >= 0.2 ? std::sin(t) : 5.0);
    return MonitorStatus::Continue();
  });
  sim.AdvanceTo(4.0);
  run.witness_events = sim.stats().witness_events;
  return run;
}

TEST(Switch, TheSolverLandsOnTheSwitchOfARampControl) {
  const SwitchRun on = SwitchRamp(true), off = SwitchRamp(false);
  EXPECT_LT(DistanceToNearest(on.t, 1.5 / 0.7), 1e-8);
  EXPECT_EQ(on.witness_events, 1);
  EXPECT_TRUE(on.right);
  EXPECT_GT(DistanceToNearest(off.t, 1.5 / 0.7), 1e-3);
  EXPECT_EQ(off.witness_events, 0);
  EXPECT_TRUE(off.right);
}

TEST(Switch, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { SwitchCriterionFromString("u2 >= Threshold", "sw"); }),
              HasSubstr("Switch 'sw': parameter 'criterion' is 'u2 >= Threshold'; expected one of 'u2 >= threshold', "
                        "'u2 > threshold', 'u2 != 0'"));
  EXPECT_EQ(SwitchCriterionFromString("u2 > threshold"), SwitchCriterion::kGreater);
  EXPECT_EQ(SwitchCriterionFromString("u2 != 0"), SwitchCriterion::kNotZero);
  EXPECT_THAT(ErrorOf([] { Switch(2, "sw", With(SwitchCriterion::kGreater, 0.0, 3)); }),
              HasSubstr("Switch 'sw': parameter 'control_size' is 3; expected 1 or the size 2"));
  EXPECT_THAT(ErrorOf([] { Switch(2, "sw", With(SwitchCriterion::kGreater, NAN)); }),
              HasSubstr("Switch 'sw': parameter 'threshold' is nan"));
  EXPECT_THAT(ErrorOf([] { Switch(0, "sw"); }), HasSubstr("Switch 'sw': parameter 'size' is 0"));
}

TEST(Switch, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("switch", "sw",
                       {{"size", {3}}, {"threshold", {0.5}}, {"control_size", {3}}, {"zero_crossings", {0}}},
                       {{"criterion", "u2 > threshold"}});
  const auto& s = dynamic_cast<const Switch&>(*made);
  ASSERT_EQ(s.num_input_ports(), 3);
  EXPECT_EQ(s.get_input_port(InputPortIndex(0)).name(), "u0");
  EXPECT_EQ(s.get_input_port(InputPortIndex(1)).name(), "control");
  EXPECT_EQ(s.get_input_port(InputPortIndex(2)).name(), "u1");
  EXPECT_EQ(s.get_input_port("control").size(), 3);
  EXPECT_EQ(s.get_output_port("y").size(), 3);
  EXPECT_EQ(s.criterion(), SwitchCriterion::kGreater);
  EXPECT_EQ(s.threshold(), 0.5);
  EXPECT_FALSE(s.zero_crossings());
  EXPECT_TRUE(s.witness_functions().empty());
  auto plain = reg.Make("switch", "sw", {{"size", {1}}});
  EXPECT_EQ(dynamic_cast<const Switch&>(*plain).criterion(), SwitchCriterion::kGreaterOrEqual);
  EXPECT_EQ(dynamic_cast<const Switch&>(*plain).witness_functions().size(), 1u);
  EXPECT_THAT(ErrorOf([&] { reg.Make("switch", "sw", {{"size", {1}}}, {{"criterion", ">="}}); }),
              HasSubstr("parameter 'criterion' is '>='; expected one of 'u2 >= threshold'"));
  EXPECT_THAT(reg.Describe("switch"), HasSubstr("output y (size 1) reads u0, control, u1"));
}

}  // namespace
}  // namespace blockwork
