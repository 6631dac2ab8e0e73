// Van der Pol as benchmarked (tests/support/vanderpol.h): the diagram of
// primitive blocks and the flat leaf at the benchmark's settings (CVODE BDF,
// rtol = atol = 1e-6) reach the reference final states, and take exactly
// the same steps (the diagram adds no arithmetic, only calls).
#include "support/vanderpol.h"
#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

namespace blockwork::test {
namespace {

struct Outcome {
  Vector x;
  SimulatorStats stats;
};

Outcome Simulate(const System& system, double t_final) {
  SimulatorConfig config;
  config.integrator = IntegratorKind::kCvodeBdf;
  config.rtol = 1e-6;
  config.atol = 1e-6;
  config.max_steps = 1000000;
  Simulator sim(system, config);
  sim.AdvanceTo(t_final);
  return {sim.get_context().continuous_state(), sim.stats()};
}

TEST(VanDerPolBenchmark, DiagramDerivativesEqualTheFlatLeaf) {
  for (double mu : {1.0, 1000.0}) {
    auto diagram = BuildVanDerPolDiagram(mu);
    VanDerPolLeaf leaf(mu);
    auto dc = diagram->CreateDefaultContext();
    auto lc = leaf.CreateDefaultContext();
    for (const auto& x : {Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(-0.3, 1.7), Eigen::Vector2d(1.2, -45.0)}) {
      dc->get_mutable_continuous_state() = x;
      lc->get_mutable_continuous_state() = x;
      Vector a(2), b(2);
      diagram->CalcTimeDerivatives(*dc, a);
      leaf.CalcTimeDerivatives(*lc, b);
      EXPECT_EQ(a, b) << "mu = " << mu;  // same operations in the same order
      EXPECT_DOUBLE_EQ(b[1], mu * (1.0 - x[0] * x[0]) * x[1] - x[0]);
    }
  }
}

// mu = 1, x(20): a non-stiff limit cycle, three periods. CVODE bounds the
// local error by ~rtol |x| per step; over three periods the global error
// measured here is 6e-6 in x1; 3e-5 (= 15 rtol |x|) leaves room for other
// SUNDIALS builds and compilers.
TEST(VanDerPolBenchmark, MuOneReachesTheReferenceAtT20) {
  auto diagram = BuildVanDerPolDiagram(kVanDerPolMu1.mu);
  VanDerPolLeaf leaf(kVanDerPolMu1.mu);
  const Outcome d = Simulate(*diagram, kVanDerPolMu1.t_final);
  const Outcome f = Simulate(leaf, kVanDerPolMu1.t_final);
  EXPECT_NEAR(d.x[0], kVanDerPolMu1.x1, 3e-5);
  EXPECT_NEAR(d.x[1], kVanDerPolMu1.x2, 3e-5);
  EXPECT_EQ(d.stats.steps, f.stats.steps);
  EXPECT_EQ(d.stats.rhs_evals, f.stats.rhs_evals);
  EXPECT_NEAR(d.x[0], f.x[0], 1e-12);
  EXPECT_NEAR(d.x[1], f.x[1], 1e-12);
}

// mu = 1000, x(3000): a relaxation oscillation (period ~ (3 - 2 ln 2) mu s)
// ending on the slow branch, where x1' = x2 ~ 1.2e-3. The error left at
// rtol 1e-6 is a phase error of the fast jumps: x1 is off by x2 * dt, here
// 3.7e-4 (dt ~ 0.3 s of 3000 s). The bound 1e-3 allows dt < 0.85 s; x2 on
// the slow branch is ~ -1/(mu x1) whatever the phase, so it is tight (1e-5).
TEST(VanDerPolBenchmark, MuThousandReachesTheReferenceAtT3000) {
  auto diagram = BuildVanDerPolDiagram(kVanDerPolMu1000.mu);
  VanDerPolLeaf leaf(kVanDerPolMu1000.mu);
  const Outcome d = Simulate(*diagram, kVanDerPolMu1000.t_final);
  const Outcome f = Simulate(leaf, kVanDerPolMu1000.t_final);
  EXPECT_NEAR(d.x[0], kVanDerPolMu1000.x1, 1e-3);
  EXPECT_NEAR(d.x[1], kVanDerPolMu1000.x2, 1e-5);
  EXPECT_EQ(d.stats.steps, f.stats.steps);
  EXPECT_NEAR(d.x[0], f.x[0], 1e-12);
  EXPECT_NEAR(d.x[1], f.x[1], 1e-12);
}

}  // namespace
}  // namespace blockwork::test
