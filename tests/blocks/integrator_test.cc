#include <blockwork/blocks/integrator.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Integrator, DerivativeIsInputAndOutputIsState) {
  Integrator integ(Vec({1.0, -2.0}), "int");
  EXPECT_EQ(integ.num_continuous_states(), 2);
  EXPECT_TRUE(integ.get_output_port().feedthrough().empty());  // output is the state
  EXPECT_FALSE(integ.get_output_port().HasDirectFeedthrough(integ.u()));
  auto ctx = integ.CreateDefaultContext();
  EXPECT_EQ(ctx->continuous_state(), Vec({1.0, -2.0}));
  // y is x itself (a state view): its value lives in the state, nothing computes it.
  EXPECT_EQ(integ.get_output_port().Eval(*ctx).data(), ctx->continuous_state().data());
  EXPECT_EQ(integ.get_output_port().Eval(*ctx), Vec({1.0, -2.0}));
  ctx->FixInputPortValue(integ.u(), Vec({3.0, 4.0}));
  EXPECT_EQ(test::Derivatives(integ, *ctx), Vec({3.0, 4.0}));
  ctx->get_mutable_continuous_state() = Vec({5.0, 6.0});
  EXPECT_EQ(integ.get_output_port().Eval(*ctx), Vec({5.0, 6.0}));
  Integrator zero(3, "z");
  EXPECT_EQ(zero.CreateDefaultContext()->continuous_state(), Vector::Zero(3));
}

TEST(Integrator, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { Integrator(0, "int"); }),
              HasSubstr("Integrator 'int': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Integrator(-1, "int"); }),
              HasSubstr("Integrator 'int': parameter 'size' is -1; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Integrator(Vector(0), "int"); }),
              HasSubstr("Integrator 'int': parameter 'initial_value' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Integrator(Vec({std::numeric_limits<double>::infinity()}), "int"); }),
              HasSubstr("Integrator 'int': parameter 'initial_value' is [inf]; expected every entry finite"));
}

TEST(Integrator, SimulatedRampAndSine) {
  // x0' = 2 (constant), x(0) = 1  ->  x0 = 1 + 2t;  x1' = cos t, x1(0) = 0  ->  x1 = sin t.
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      2, [](double t, VectorRef y) { y << 2.0, std::cos(t); }, "src");
  auto* integ = b.AddSystem<Integrator>(Vec({1.0, 0.0}), "int");
  b.Connect(src->get_output_port(), integ->get_input_port());
  b.ExportOutput(integ->get_output_port(), "x");
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  for (double t : {0.5, 1.7, 3.0}) {
    sim.AdvanceTo(t);
    const Vector x = d->get_output_port().Eval(sim.get_context());
    EXPECT_NEAR(x[0], 1.0 + 2.0 * t, 1e-9) << "t = " << t;
    EXPECT_NEAR(x[1], std::sin(t), 1e-8) << "t = " << t;  // ~100 * rtol
  }
}

}  // namespace
}  // namespace blockwork
