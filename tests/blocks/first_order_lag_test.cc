#include <blockwork/blocks/first_order_lag.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(FirstOrderLag, DerivativeAndNoFeedthrough) {
  FirstOrderLag lag(Vec({0.5, 2.0}), "lag");
  EXPECT_TRUE(lag.get_output_port().feedthrough().empty());
  EXPECT_EQ(lag.num_continuous_states(), 2);
  auto ctx = lag.CreateDefaultContext();
  ctx->FixInputPortValue(lag.u(), Vec({1.0, 4.0}));
  ctx->get_mutable_continuous_state() = Vec({0.5, 2.0});
  // (u - x) / tau = (0.5 / 0.5, 2 / 2)
  EXPECT_EQ(test::Derivatives(lag, *ctx), Vec({1.0, 1.0}));
  EXPECT_EQ(lag.get_output_port().Eval(*ctx), Vec({0.5, 2.0}));
  // tau is a parameter of the context.
  ctx->get_mutable_numeric_parameter(lag.tau_parameter()) = Vec({0.25, 4.0});
  EXPECT_EQ(test::Derivatives(lag, *ctx), Vec({2.0, 0.5}));
  Vector xdot(2);
  EXPECT_EQ(test::CountAllocations([&] { lag.CalcTimeDerivatives(*ctx, xdot); }), 0);
}

TEST(FirstOrderLag, StartAtRestOnItsInput) {
  FirstOrderLag::Options options;
  options.initial_value = Vec({9.0});
  FirstOrderLag plain(0.1, 1, "plain", options);
  options.start_at_rest = true;
  FirstOrderLag rest(0.1, 1, "rest", options);
  EXPECT_EQ(plain.num_initialization_events(), 0);
  ASSERT_EQ(rest.num_initialization_events(), 1);
  auto ctx = rest.CreateDefaultContext();
  EXPECT_EQ(ctx->continuous_state(), Vec({9.0}));
  ctx->FixInputPortValue(rest.u(), Vec({3.0}));
  rest.RunInitializationEvents(*ctx);
  EXPECT_EQ(ctx->continuous_state(), Vec({3.0}));
  EXPECT_EQ(test::Derivatives(rest, *ctx), Vec({0.0}));
}

// u = 1 from t = 0 into 1/(tau s + 1) at rest: y = 1 - exp(-t / tau).
TEST(FirstOrderLag, SimulatedStepResponse) {
  const Vector tau = Vec({0.5, 0.05});
  DiagramBuilder b("d");
  auto* one = b.AddSystem<Constant>(Vec({1.0, 1.0}), "one");
  auto* lag = b.AddSystem<FirstOrderLag>(tau, "lag");
  b.Connect(one->get_output_port(), lag->get_input_port());
  b.ExportOutput(lag->get_output_port(), "y");
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  for (double t : {0.01, 0.1, 0.5, 1.0, 2.0}) {
    sim.AdvanceTo(t);
    const Vector y = d->get_output_port().Eval(sim.get_context());
    for (int i = 0; i < 2; ++i) {
      // Global error of a few hundred local tolerances at most.
      EXPECT_NEAR(y[i], 1.0 - std::exp(-t / tau[i]), 1e-6) << "t = " << t << ", i = " << i;
    }
  }
}

TEST(FirstOrderLag, SimulatedStartAtRestStaysAtRest) {
  DiagramBuilder b("d");
  auto* c = b.AddSystem<Constant>(Vec({3.0}), "c");
  FirstOrderLag::Options options;
  options.start_at_rest = true;
  auto* lag = b.AddSystem<FirstOrderLag>(0.2, 1, "lag", options);
  b.Connect(c->get_output_port(), lag->get_input_port());
  b.ExportOutput(lag->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(1.0);
  EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], 3.0);  // dx/dt = 0 exactly
}

TEST(FirstOrderLag, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { FirstOrderLag(0.0, 1, "lag"); }),
              HasSubstr("FirstOrderLag 'lag': parameter 'tau' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { FirstOrderLag(Vec({1.0, -2.0}), "lag"); }),
              HasSubstr("FirstOrderLag 'lag': parameter 'tau' is [1, -2]; expected every entry finite and > 0 "
                        "(entry 1 is not)"));
  EXPECT_THAT(ErrorOf([] { FirstOrderLag(1.0, 0, "lag"); }),
              HasSubstr("FirstOrderLag 'lag': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { FirstOrderLag(Vector(0), "lag"); }),
              HasSubstr("FirstOrderLag 'lag': parameter 'tau' is empty; expected at least one entry"));
  FirstOrderLag::Options options;
  options.initial_value = Vec({1.0, 2.0, 3.0});
  EXPECT_THAT(ErrorOf([&] { FirstOrderLag(1.0, 2, "lag", options); }),
              HasSubstr("FirstOrderLag 'lag': parameter 'initial_value' is of size 3; expected size 2"));
}

}  // namespace
}  // namespace blockwork
