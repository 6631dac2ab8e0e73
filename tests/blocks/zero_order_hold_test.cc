#include <blockwork/blocks/zero_order_hold.h>

#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(ZeroOrderHold, OutputIsTheHeldStateNotTheInput) {
  ZeroOrderHold zoh(Vec({7.0, 8.0}), 0.1, 0.05, "zoh");
  EXPECT_TRUE(zoh.get_output_port().feedthrough().empty());
  EXPECT_EQ(zoh.num_discrete_states(), 2);
  ASSERT_EQ(zoh.periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(zoh.periodic_discrete_updates()[0].period, 0.1);
  EXPECT_EQ(zoh.periodic_discrete_updates()[0].offset, 0.05);
  auto ctx = zoh.CreateDefaultContext();
  ctx->FixInputPortValue(zoh.u(), Vec({1.0, 2.0}));
  EXPECT_EQ(zoh.get_output_port().Eval(*ctx), Vec({7.0, 8.0}));  // initial value until sampled
  EXPECT_EQ(test::DiscreteUpdate(zoh, *ctx), Vec({1.0, 2.0}));      // the update samples u
  ctx->get_mutable_discrete_state() = test::DiscreteUpdate(zoh, *ctx);
  ctx->FixInputPortValue(zoh.u(), Vec({3.0, 4.0}));
  EXPECT_EQ(zoh.get_output_port().Eval(*ctx), Vec({1.0, 2.0}));  // held, not the new input
}

TEST(ZeroOrderHold, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold(1, 0.0, 0.0, "zoh"); }),
              HasSubstr("ZeroOrderHold 'zoh': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold(1, -0.1, 0.0, "zoh"); }),
              HasSubstr("ZeroOrderHold 'zoh': parameter 'period' is -0.1; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold(1, 0.1, -1.0, "zoh"); }),
              HasSubstr("ZeroOrderHold 'zoh': parameter 'offset' is -1; expected a finite value >= 0"));
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold(0, 0.1, 0.0, "zoh"); }),
              HasSubstr("ZeroOrderHold 'zoh': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold(Vector(0), 0.1, 0.0, "zoh"); }),
              HasSubstr("ZeroOrderHold 'zoh': parameter 'initial_value' is empty; expected at least one entry"));
}

double U(double t) { return t * t + std::sin(3.0 * t); }

TEST(ZeroOrderHold, SimulatedOutputIsTheInputAtExactSampleTimes) {
  // Purely discrete diagram (no continuous state): source -> zoh.
  const double period = 0.1, offset = 0.05;
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y[0] = U(t); }, "src");
  auto* zoh = b.AddSystem<ZeroOrderHold>(Vec({-1.0}), period, offset, "zoh");
  b.Connect(src->get_output_port(), zoh->get_input_port());
  b.ExportOutput(zoh->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(0.02);  // before the first sample: the initial value
  EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], -1.0);
  for (int k = 0; k < 50; ++k) {
    const double t_k = offset + k * period;
    sim.AdvanceTo(t_k + 0.5 * period);  // midway to the next sample
    EXPECT_DOUBLE_EQ(d->get_output_port().Eval(sim.get_context())[0], U(t_k)) << "k = " << k;
  }
}

TEST(ZeroOrderHold, SamplesAContinuousSignalWithAnUpdateAtTimeZero) {
  // integrator of 1 (x = t) -> zoh with offset 0: the first update is at t = 0.
  DiagramBuilder b("d");
  auto* one = b.AddSystem<TimeFunctionSource>(1, [](double, VectorRef y) { y[0] = 1.0; }, "one");
  auto* x = b.AddSystem<Integrator>(Vec({2.0}), "x");
  auto* zoh = b.AddSystem<ZeroOrderHold>(Vec({-5.0}), 0.25, 0.0, "zoh");
  b.Connect(one->get_output_port(), x->get_input_port());
  b.Connect(x->get_output_port(), zoh->get_input_port());
  b.ExportOutput(zoh->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  sim.Initialize();
  EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], 2.0);  // sampled at t = 0
  for (int k = 0; k < 12; ++k) {
    sim.AdvanceTo(0.25 * k + 0.1);
    EXPECT_NEAR(d->get_output_port().Eval(sim.get_context())[0], 2.0 + 0.25 * k, 1e-9) << "k = " << k;
  }
}

}  // namespace
}  // namespace blockwork
