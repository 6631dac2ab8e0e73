#include <blockwork/blocks/nonlinear/relay.h>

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

TEST(Relay, OutputFollowsTheBandAndTheMode) {
  Relay r(0.5, -0.3, 2.0, -1.0, 1, "relay");
  EXPECT_TRUE(r.get_output_port().HasDirectFeedthrough(r.u()));
  auto ctx = r.CreateDefaultContext();
  EXPECT_EQ(ctx->discrete_state(), Vec({0.0}));  // initially off
  auto y_at = [&](double u, double mode) {
    ctx->FixInputPortValue(r.u(), Vec({u}));
    ctx->get_mutable_discrete_state()(0) = mode;
    return r.get_output_port().Eval(*ctx)(0);
  };
  EXPECT_EQ(y_at(0.6, 0.0), 2.0);   // above the on point: on whatever the mode
  EXPECT_EQ(y_at(-0.4, 1.0), -1.0);  // below the off point: off
  EXPECT_EQ(y_at(0.1, 1.0), 2.0);   // inside the band: the mode
  EXPECT_EQ(y_at(0.1, 0.0), -1.0);
  EXPECT_EQ(y_at(0.5, 0.0), -1.0);  // at the on point, not above it: still off
  // The witnesses: the on point rising switches on, the off point falling off.
  ASSERT_EQ(r.witness_functions().size(), 2u);
  EXPECT_EQ(r.witness_functions()[0].name, "u0_on");
  EXPECT_EQ(r.witness_functions()[0].direction, CrossingDirection::kRising);
  EXPECT_EQ(r.witness_functions()[1].direction, CrossingDirection::kFalling);
  ctx->FixInputPortValue(r.u(), Vec({0.5}));
  ctx->get_mutable_discrete_state()(0) = 0.0;
  EXPECT_DOUBLE_EQ(r.CalcWitnessValue(*ctx, 0), 0.0);
  EXPECT_TRUE(r.HandleWitness(*ctx, 0).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0}));
  EXPECT_EQ(r.get_output_port().Eval(*ctx)(0), 2.0);
  ctx->FixInputPortValue(r.u(), Vec({-0.3}));
  EXPECT_TRUE(r.HandleWitness(*ctx, 1).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({0.0}));
  // The per-step publish sets the mode to the side of the band u is on.
  ctx->FixInputPortValue(r.u(), Vec({3.0}));
  EXPECT_TRUE(r.Publish(*ctx).succeeded());
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0}));
  ctx->FixInputPortValue(r.u(), Vec({0.0}));
  EXPECT_TRUE(r.Publish(*ctx).did_nothing());
  EXPECT_EQ(ctx->discrete_state(), Vec({1.0}));
}

// u = sin t, on above 0.5, off below -0.3: on at π/6, off at π + asin 0.3,
// on again at 2π + π/6 (the falling crossing of 0.5 and the rising one of
// -0.3 change nothing).
double Mode(double t, bool initial_on) {
  const double on1 = M_PI / 6, off1 = M_PI + std::asin(0.3), on2 = 2 * M_PI + M_PI / 6;
  if (t < on1) return initial_on ? 1.0 : 0.0;
  if (t < off1) return 1.0;
  if (t < on2) return 0.0;
  return 1.0;
}

TEST(Relay, SwitchesAtTheAnalyticTimesOfASine) {
  auto sine = [](double t, VectorRef u) { u(0) = std::sin(t); };
  const std::vector<double> times = {M_PI / 6, M_PI + std::asin(0.3), 2 * M_PI + M_PI / 6};
  auto make = [](bool zc, bool initial_on) {
    Relay::Options o;
    o.zero_crossings = zc;
    o.initial_on = initial_on;
    return std::make_unique<Relay>(0.5, -0.3, 2.0, -1.0, 1, "relay", o);
  };
  const auto on = nonlinear_test::Drive(make(true, false), 1, sine, 8.0);
  for (double ts : times) EXPECT_LT(DistanceToNearest(on.t, ts), 1e-8) << ts;
  EXPECT_EQ(on.stats.witness_events, 3);
  for (std::size_t k = 0; k < on.t.size(); ++k) {
    // At a located switching time the event has run: the new mode.
    const double t = on.t[k] + 1e-7;
    EXPECT_EQ(on.y[k](0), Mode(t, false) != 0.0 ? 2.0 : -1.0) << on.t[k];
  }
  // Starting on: on up to off1 (the first rising crossing of 0.5 changes nothing).
  const auto started_on = nonlinear_test::Drive(make(true, true), 1, sine, 8.0);
  EXPECT_EQ(started_on.y.front()(0), 2.0);
  EXPECT_EQ(started_on.stats.witness_events, 3);
  for (std::size_t k = 0; k < started_on.t.size(); ++k)
    EXPECT_EQ(started_on.y[k](0), Mode(started_on.t[k] + 1e-7, true) != 0.0 ? 2.0 : -1.0) << started_on.t[k];

  // Without zero crossings no step lands on a switch, but the mode follows u
  // (the per-step publish): the output is right at every step.
  const auto off = nonlinear_test::Drive(make(false, false), 1, sine, 8.0);
  for (double ts : times) EXPECT_GT(DistanceToNearest(off.t, ts), 1e-6) << ts;
  EXPECT_EQ(off.stats.witness_events, 0);
  for (std::size_t k = 0; k < off.t.size(); ++k)
    EXPECT_EQ(off.y[k](0), Mode(off.t[k], false) != 0.0 ? 2.0 : -1.0) << off.t[k];
}

TEST(Relay, AnInputOutsideTheBandAtTheStartSetsTheMode) {
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef u) { u(0) = 1.0 - t; }), "src");
  auto* relay = b.AddSystem<Relay>(0.5, 0.5, 1.0, 0.0, 1, "relay");  // no hysteresis: a comparator
  b.Connect(src->get_output_port(), relay->get_input_port());
  auto d = b.Build();
  Simulator sim(*d, nonlinear_test::Tight());
  sim.Initialize();
  EXPECT_EQ(sim.get_context().GetSubsystemContext(*relay).discrete_state(), Vec({1.0}));
  sim.AdvanceTo(1.0);
  EXPECT_EQ(sim.get_context().GetSubsystemContext(*relay).discrete_state(), Vec({0.0}));
  EXPECT_EQ(sim.stats().witness_events, 1);  // the falling crossing at t = 0.5
}

TEST(Relay, BadParametersAreNamed) {
  EXPECT_THAT(ErrorOf([] { Relay(-0.5, 0.5, 1.0, 0.0, 1, "relay"); }),
              HasSubstr("Relay 'relay': parameter 'switch_on_point' is [-0.5]; expected switch_on_point >= "
                        "switch_off_point entrywise, but switch_on_point[0] = -0.5 < switch_off_point[0] = 0.5"));
  EXPECT_THAT(ErrorOf([] { Relay(Vec({1.0}), Vec({0.0, 0.0}), Vec({1.0}), Vec({0.0}), "relay"); }),
              HasSubstr("parameter 'switch_off_point' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { Relay(1.0, 0.0, NAN, 0.0, 1, "relay"); }),
              HasSubstr("Relay 'relay': parameter 'on_value' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Relay(1.0, 0.0, 1.0, 0.0, 0, "relay"); }), HasSubstr("parameter 'size' is 0"));
  EXPECT_THAT(ErrorOf([] { Relay(Vector(), Vector(), Vector(), Vector(), "relay"); }),
              HasSubstr("parameter 'switch_on_point' is empty"));
}

TEST(Relay, ByName) {
  const BlockRegistry reg = nonlinear_test::NonlinearRegistry();
  auto made = reg.Make("relay", "r",
                       {{"switch_on_point", {1, 2}}, {"switch_off_point", {0}}, {"on_value", {5}}, {"off_value", {-5}},
                        {"initial_on", {1}}, {"zero_crossings", {0}}});
  const auto& r = dynamic_cast<const Relay&>(*made);
  EXPECT_EQ(r.get_input_port("u").size(), 2);
  EXPECT_EQ(r.get_output_port("y").size(), 2);
  EXPECT_EQ(r.switch_on_point(), Vec({1.0, 2.0}));
  EXPECT_EQ(r.switch_off_point(), Vec({0.0, 0.0}));
  EXPECT_EQ(r.on_value(), Vec({5.0, 5.0}));
  EXPECT_EQ(r.off_value(), Vec({-5.0, -5.0}));
  EXPECT_TRUE(r.initial_on());
  EXPECT_FALSE(r.zero_crossings());
  EXPECT_TRUE(r.witness_functions().empty());
  EXPECT_EQ(r.CreateDefaultContext()->discrete_state(), Vec({1.0, 1.0}));
  EXPECT_THAT(reg.Describe("relay"), HasSubstr("output y (size 1) reads u"));
}

}  // namespace
}  // namespace blockwork
