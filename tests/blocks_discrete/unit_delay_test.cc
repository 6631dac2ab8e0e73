#include <blockwork/blocks/discrete/unit_delay.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/error_of.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

double U(double t) { return t * t + std::sin(3.0 * t); }

TEST(UnitDelay, TheOutputIsTheSampleOfThePreviousTick) {
  UnitDelay d(Vec({7.0, 8.0}), 0.1, 0.05, "d");
  EXPECT_TRUE(d.get_output_port().feedthrough().empty());
  EXPECT_EQ(d.num_discrete_states(), 4);
  ASSERT_EQ(d.periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(d.periodic_discrete_updates()[0].period, 0.1);
  EXPECT_EQ(d.periodic_discrete_updates()[0].offset, 0.05);
  auto ctx = d.CreateDefaultContext();
  ctx->FixInputPortValue(d.u(), Vec({1.0, 2.0}));
  EXPECT_EQ(d.get_output_port().Eval(*ctx), Vec({7.0, 8.0}));
  ctx->get_mutable_discrete_state() = test::DiscreteUpdate(d, *ctx);  // tick 0 samples [1, 2]
  EXPECT_EQ(d.get_output_port().Eval(*ctx), Vec({7.0, 8.0}));         // still u(t_{-1})
  ctx->FixInputPortValue(d.u(), Vec({3.0, 4.0}));
  ctx->get_mutable_discrete_state() = test::DiscreteUpdate(d, *ctx);  // tick 1
  EXPECT_EQ(d.get_output_port().Eval(*ctx), Vec({1.0, 2.0}));         // u(t_0), not the ZOH's u(t_1)
}

TEST(UnitDelay, SimulatedOutputIsTheInputOnePeriodEarlier) {
  const double period = 0.1, offset = 0.05;
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = U(t); }), "src");
  auto* delay = b.AddSystem<UnitDelay>(Vec({-1.0}), period, offset, "delay");
  b.Connect(src->get_output_port(), delay->get_input_port());
  b.ExportOutput(delay->get_output_port(), "y");
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(0.02);  // before t_0
  EXPECT_EQ(diagram->get_output_port().Eval(sim.get_context())[0], -1.0);
  for (int k = 0; k < 40; ++k) {
    const double t_k = offset + k * period;
    const double expected = k == 0 ? -1.0 : U(offset + (k - 1) * period);
    sim.AdvanceTo(t_k);  // at the tick, after its events
    EXPECT_DOUBLE_EQ(diagram->get_output_port().Eval(sim.get_context())[0], expected) << "k = " << k;
    sim.AdvanceTo(t_k + 0.5 * period);  // between ticks: held
    EXPECT_DOUBLE_EQ(diagram->get_output_port().Eval(sim.get_context())[0], expected) << "k = " << k;
  }
}

TEST(UnitDelay, ASameRateDiscreteInputIsReadBeforeItsTick) {
  // src -> zoh -> delay, both at the same ticks: the delay samples the ZOH's
  // pre-tick value u(t_{k-1}) at t_k, so y = u(t_{k-2}) on [t_k, t_{k+1}).
  const double period = 0.25;
  DiagramBuilder b("chain");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = U(t); }), "src");
  auto* zoh = b.AddSystem<ZeroOrderHold>(Vec({0.0}), period, 0.0, "zoh");
  auto* delay = b.AddSystem<UnitDelay>(1, period, 0.0, "delay");
  b.Connect(src->get_output_port(), zoh->get_input_port());
  b.Connect(zoh->get_output_port(), delay->get_input_port());
  b.ExportOutput(delay->get_output_port(), "y");
  auto diagram = b.Build();
  Simulator sim(*diagram);
  for (int k = 0; k < 10; ++k) {
    sim.AdvanceTo(k * period + 0.1);
    const double expected = k < 2 ? 0.0 : U((k - 2) * period);
    EXPECT_DOUBLE_EQ(diagram->get_output_port().Eval(sim.get_context())[0], expected) << "k = " << k;
  }
}

TEST(UnitDelay, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { UnitDelay(1, 0.0, 0.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(1, -0.1, 0.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'period' is -0.1; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(1, INFINITY, 0.0, "d"); }), HasSubstr("parameter 'period' is inf"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(1, 0.1, -1.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'offset' is -1; expected a finite value >= 0"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(0, 0.1, 0.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(Vector(0), 0.1, 0.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'initial_value' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { UnitDelay(Vec({NAN}), 0.1, 0.0, "d"); }),
              HasSubstr("UnitDelay 'd': parameter 'initial_value'"));
}

TEST(UnitDelay, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterDiscreteBlocks(registry);
  auto made = registry.Make("unit_delay", "z",
                            {{"period", {0.2}}, {"offset", {0.1}}, {"size", {3}}, {"initial_value", {4.0}}});
  const auto& d = dynamic_cast<const UnitDelay&>(*made);
  EXPECT_EQ(d.size(), 3);
  EXPECT_EQ(d.period(), 0.2);
  EXPECT_EQ(d.offset(), 0.1);
  EXPECT_EQ(d.get_input_port("u").size(), 3);
  EXPECT_EQ(d.get_output_port("y").size(), 3);
  auto ctx = d.CreateDefaultContext();
  EXPECT_EQ(d.get_output_port().Eval(*ctx), Vec({4.0, 4.0, 4.0}));
  EXPECT_EQ(dynamic_cast<const UnitDelay&>(*registry.Make("unit_delay", "z", {{"period", {0.2}}})).size(), 1);
  EXPECT_THAT(registry.Describe("unit_delay"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("unit_delay", "z", {}); }), HasSubstr("period"));
}

}  // namespace
}  // namespace blockwork
