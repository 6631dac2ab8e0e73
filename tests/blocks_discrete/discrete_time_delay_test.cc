#include <blockwork/blocks/discrete/discrete_time_delay.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

double U0(double t) { return t * t + std::sin(3.0 * t); }
double U1(double t) { return std::cos(2.0 * t) - t; }

TEST(DiscreteTimeDelay, SimulatedOutputIsTheInputNPeriodsEarlier) {
  const double period = 0.1, offset = 0.03;
  const int n_steps = 3;
  // Initial history, oldest first: u(t_-3) = [10, 20], u(t_-2) = [11, 21], u(t_-1) = [12, 22].
  Vector history(6);
  history << 10, 20, 11, 21, 12, 22;
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(2, TimeFunctionSource::WritingFunction([](double t, VectorRef y) {
                                                y[0] = U0(t);
                                                y[1] = U1(t);
                                              }),
                                              "src");
  auto* delay = b.AddSystem<DiscreteTimeDelay>(2, period, n_steps, history, offset, "delay");
  EXPECT_TRUE(delay->get_output_port().feedthrough().empty());
  EXPECT_EQ(delay->num_discrete_states(), 2 * (n_steps + 1) + 1);
  b.Connect(src->get_output_port(), delay->get_input_port());
  b.ExportOutput(delay->get_output_port(), "y");
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(0.01);  // before t_0: the oldest history entry
  EXPECT_EQ(diagram->get_output_port().Eval(sim.get_context()), history.head(2));
  for (int k = 0; k < 30; ++k) {
    const double t_k = offset + k * period;
    Vector expected(2);
    if (k < n_steps) {
      expected = history.segment(2 * k, 2);
    } else {
      const double t = offset + (k - n_steps) * period;
      expected << U0(t), U1(t);
    }
    for (double t : {t_k, t_k + 0.7 * period}) {  // at the tick (after its events) and held
      sim.AdvanceTo(t);
      const Vector y = diagram->get_output_port().Eval(sim.get_context());
      EXPECT_DOUBLE_EQ(y[0], expected[0]) << "k = " << k;
      EXPECT_DOUBLE_EQ(y[1], expected[1]) << "k = " << k;
    }
  }
}

TEST(DiscreteTimeDelay, OneStepIsAUnitDelayAndAScalarHistoryFillsEverySlot) {
  DiscreteTimeDelay d(1, 0.5, 1, Vector::Constant(1, 9.0), 0.0, "d");
  auto ctx = d.CreateDefaultContext();
  EXPECT_EQ(d.get_output_port().Eval(*ctx)[0], 9.0);
  for (int k = 0; k < 5; ++k) {
    ctx->FixInputPortValue(d.u(), Vector::Constant(1, k));
    ctx->get_mutable_discrete_state() = test::DiscreteUpdate(d, *ctx);
    EXPECT_EQ(d.get_output_port().Eval(*ctx)[0], k == 0 ? 9.0 : k - 1.0) << "k = " << k;
  }
  DiscreteTimeDelay d4(2, 0.5, 4, Vector::Constant(2, -3.0), 0.0, "d4");
  auto c4 = d4.CreateDefaultContext();
  c4->FixInputPortValue(d4.u(), Vector::Constant(2, 1.0));
  for (int k = 0; k < 6; ++k) {
    c4->get_mutable_discrete_state() = test::DiscreteUpdate(d4, *c4);
    EXPECT_EQ(d4.get_output_port().Eval(*c4)[1], k < 4 ? -3.0 : 1.0) << "k = " << k;
  }
}

TEST(DiscreteTimeDelay, TheUpdateDoesNotAllocate) {
  DiscreteTimeDelay d(3, 0.5, 5, Vector(), 0.0, "d");
  auto ctx = d.CreateDefaultContext();
  ctx->FixInputPortValue(d.u(), Vector::Ones(3));
  Vector next(d.num_discrete_states());
  Vector y(3);
  const long n = test::CountAllocations([&] {
    for (int k = 0; k < 10; ++k) {
      next = ctx->discrete_state();
      d.CalcDiscreteUpdate(*ctx, next);
      ctx->get_mutable_discrete_state() = next;
      d.CalcOutput(*ctx, d.y(), y);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y, Vector::Ones(3));  // u(t_4) after 10 ticks (k = 9: u(t_4) = 1)
}

TEST(DiscreteTimeDelay, ABadSlotIndexFailsTheUpdate) {
  DiscreteTimeDelay d(1, 0.5, 3, Vector(), 0.0, "d");
  auto ctx = d.CreateDefaultContext();
  ctx->FixInputPortValue(d.u(), Vector::Ones(1));
  Vector next(d.num_discrete_states());
  for (double bad : {3.0, -1.0, 0.5, static_cast<double>(NAN)}) {
    ctx->get_mutable_discrete_state()[4] = bad;
    next = ctx->discrete_state();
    const EventStatus status = d.CalcDiscreteUpdate(*ctx, next);
    EXPECT_TRUE(status.failed()) << bad;
    EXPECT_THAT(status.message(), HasSubstr("the ring buffer's slot (discrete state 4) is"));
    EXPECT_THAT(status.message(), HasSubstr("expected an integer in 0..2"));
  }
}

TEST(DiscreteTimeDelay, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1, 0.1, 0, Vector(), 0.0, "d"); }),
              HasSubstr("DiscreteTimeDelay 'd': parameter 'delay_steps' is 0; expected an integer >= 1"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1, 0.1, -2, Vector(), 0.0, "d"); }),
              HasSubstr("parameter 'delay_steps' is -2"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1, 0.0, 1, Vector(), 0.0, "d"); }),
              HasSubstr("DiscreteTimeDelay 'd': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1, 0.1, 1, Vector(), -0.5, "d"); }),
              HasSubstr("DiscreteTimeDelay 'd': parameter 'offset' is -0.5; expected a finite value >= 0"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(0, 0.1, 1, Vector(), 0.0, "d"); }),
              HasSubstr("DiscreteTimeDelay 'd': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(2, 0.1, 3, Vector::Zero(4), 0.0, "d"); }),
              HasSubstr("DiscreteTimeDelay 'd': parameter 'initial_history' is 4 entries; expected 0, size (2) or "
                        "size * delay_steps (6) entries"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1, 0.1, 2, Vector::Constant(1, NAN), 0.0, "d"); }),
              HasSubstr("parameter 'initial_history'"));
  EXPECT_THAT(ErrorOf([] { DiscreteTimeDelay(1000, 0.1, 1 << 20, Vector(), 0.0, "d"); }),
              HasSubstr("parameter 'delay_steps' is 1048576; expected size * (delay_steps + 1) + 1 <= 1048576"));
}

TEST(DiscreteTimeDelay, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterDiscreteBlocks(registry);
  auto made = registry.Make("discrete_time_delay", "z3",
                            {{"period", {0.2}}, {"delay_steps", {2}}, {"size", {2}}, {"offset", {0.1}},
                             {"initial_history", {1, 2, 3, 4}}});
  const auto& d = dynamic_cast<const DiscreteTimeDelay&>(*made);
  EXPECT_EQ(d.size(), 2);
  EXPECT_EQ(d.delay_steps(), 2);
  EXPECT_EQ(d.period(), 0.2);
  EXPECT_EQ(d.offset(), 0.1);
  EXPECT_EQ(d.get_input_port("u").size(), 2);
  auto ctx = d.CreateDefaultContext();
  const Vector y0 = d.get_output_port("y").Eval(*ctx);
  EXPECT_EQ(y0[0], 1.0);
  EXPECT_EQ(y0[1], 2.0);
  EXPECT_THAT(registry.Describe("discrete_time_delay"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_time_delay", "z", {{"period", {0.1}}}); }),
              HasSubstr("delay_steps"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_time_delay", "z", {{"period", {0.1}}, {"delay_steps", {1.5}}}); }),
              HasSubstr("delay_steps"));
}

}  // namespace
}  // namespace blockwork
