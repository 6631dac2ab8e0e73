// Van der Pol from primitive blocks (docs/performance.md §5):
//   x1' = x2,  x2' = mu (1 - x1^2) x2 - x1,  x(0) = [2, 0],
// built from two integrators, a constant, products, adders and a gain, and
// checked against reference values of x(20) for mu = 1.
#include "support/vanderpol.h"
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::Vec;

// The same diagram the benchmark times (tests/support/vanderpol.h), so the
// benchmarked model is the tested one.
std::unique_ptr<Diagram> VanDerPol(double mu) { return test::BuildVanDerPolDiagram(mu); }

TEST(VanDerPolFromPrimitives, DerivativesMatchTheEquations) {
  auto d = VanDerPol(1.5);
  auto ctx = d->CreateDefaultContext();
  ctx->get_mutable_continuous_state() = Vec({0.5, -2.0});  // leaf order x1, x2
  Vector xdot(2);
  d->CalcTimeDerivatives(*ctx, xdot);
  EXPECT_DOUBLE_EQ(xdot[0], -2.0);
  EXPECT_DOUBLE_EQ(xdot[1], 1.5 * (1.0 - 0.25) * -2.0 - 0.5);
}

TEST(VanDerPolFromPrimitives, DerivativesDoNotAllocate) {
  auto d = VanDerPol(1.0);
  auto ctx = d->CreateDefaultContext();
  Vector xdot(2);
  d->CalcTimeDerivatives(*ctx, xdot);  // warm-up
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 1000; ++i) {
      ctx->get_mutable_continuous_state()[0] = 1e-3 * i;
      d->CalcTimeDerivatives(*ctx, xdot);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_DOUBLE_EQ(xdot[1], (1.0 - 0.999 * 0.999) * 0.0 - 0.999);  // x2 = 0
}

TEST(VanDerPolFromPrimitives, MuOneMatchesReferenceAtT20) {
  auto d = VanDerPol(1.0);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-10;
  Simulator sim(*d, config);
  sim.AdvanceTo(20.0);
  // Reference x(20) = [2.008150, -0.042509], given to 6 decimals (rounding
  // error <= 5e-7); at rtol 1e-10 the solution's own error is far smaller.
  EXPECT_NEAR(d->get_output_port("x1").Eval(sim.get_context())[0], 2.008150, 1e-6);
  EXPECT_NEAR(d->get_output_port("x2").Eval(sim.get_context())[0], -0.042509, 1e-6);
}

TEST(VanDerPolFromPrimitives, StiffMuThousandMatchesReferenceAtT3000) {
  // Relaxation oscillation: x1 jumps between about +-2 in O(1/mu) time every
  // ~(3 - 2 ln 2) mu s; BDF takes the slow phases in large steps.
  auto d = VanDerPol(1000.0);
  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-9;
  config.max_steps = 1000000;
  Simulator sim(*d, config);
  sim.AdvanceTo(3000.0);
  // Reference x(3000) = [-1.510607, 0.001178], given to 6 decimals. On the
  // slow manifold x2 ~ -x1 / (mu (x1^2 - 1)) is tiny and x1 drifts slowly,
  // so x1 is the sensitive one (this run: 1.2e-6 from the reference).
  EXPECT_NEAR(d->get_output_port("x1").Eval(sim.get_context())[0], -1.510607, 5e-6);
  EXPECT_NEAR(d->get_output_port("x2").Eval(sim.get_context())[0], 0.001178, 2e-6);
}

}  // namespace
}  // namespace blockwork
