// The Simulator's linear solvers and Newton settings: kDense (Eigen LU)
// against a closed form; LinearSolverKind::kAuto (the default) picks dense,
// banded or KLU from the system's size and detected band; the Newton
// settings of SimulatorConfig (max_nonlinear_iterations,
// nonlinear_convergence_coefficient) reach CVODE and ARKODE, with ESDIRK's
// own defaults 10 and 0.3.
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace blockwork::simtest {
namespace {

bool HaveKlu() {
  LinearOde ode("decay", -Matrix::Identity(2, 2), Vector::Ones(2));
  SimulatorConfig c;
  c.linear_solver = LinearSolverKind::kKlu;
  return test::ErrorOf([&] { Simulator sim(ode, c); }) == "(no error)";
}

/// n first-order lags in a chain (lower bandwidth `lower`: state i is driven
/// by states i-1 .. i-lower), time constants log-spaced from 1e-4 s to 1 s.
Matrix Chain(int n, int lower = 1) {
  Matrix a = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const double tau = std::pow(10.0, -4.0 + 4.0 * i / std::max(n - 1, 1));
    a(i, i) = -1.0 / tau;
    for (int m = 1; m <= lower && i - m >= 0; ++m) a(i, i - m) = 1.0 / (tau * lower);
  }
  return a;
}

struct SolverRun {
  std::optional<LinearSolverKind> before, chosen;
  SimulatorStats stats;
  Vector x;
};

SolverRun Simulate(const Matrix& a, SimulatorConfig config, double tf = 0.5) {
  const int n = static_cast<int>(a.rows());
  LinearOde ode("chain", a, Vector::Unit(n, 0));
  config.rtol = 1e-8;
  config.atol = 1e-10;
  Simulator sim(ode, config);
  SolverRun r;
  r.before = sim.linear_solver();
  sim.AdvanceTo(tf);
  r.chosen = sim.linear_solver();
  r.stats = sim.stats();
  r.x = sim.get_context().continuous_state();
  return r;
}

SimulatorConfig With(LinearSolverKind ls, IntegratorKind kind = IntegratorKind::kCvodeBdf) {
  SimulatorConfig c;
  c.integrator = kind;
  c.linear_solver = ls;
  return c;
}

// kDense is the Eigen LU (framework/sundials/eigen_dense_solver.h; its own tests in
// eigen_dense_solver_test.cc): a stiff, fully coupled linear ODE against its
// closed form, x(t) = V exp(D t) V^-1 x0, eigenvalues -1 .. -1e6.
TEST(SimulatorLinearSolver, DenseMatchesClosedFormOnAStiffLinearOde) {
  Matrix v(4, 4);
  v << 1, 0.5, 0.2, 0.1,  //
      0.3, 1, 0.4, 0.2,   //
      -0.2, 0.1, 1, 0.5,  //
      0.1, -0.3, 0.2, 1;
  const Vector d = (Vector(4) << -1.0, -1e2, -1e4, -1e6).finished();
  const Matrix vinv = v.inverse();
  const Matrix a = v * d.asDiagonal() * vinv;
  const Vector x0 = (Vector(4) << 1.0, -0.5, 0.25, 2.0).finished();
  auto exact = [&](double t) -> Vector { return v * (d * t).array().exp().matrix().asDiagonal() * vinv * x0; };
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kArkodeEsdirk}) {
    LinearOde ode("stiff", a, x0);
    SimulatorConfig config = With(LinearSolverKind::kDense, kind);
    config.rtol = 1e-10;
    config.atol = 1e-12;
    Simulator sim(ode, config);
    for (double t : {1e-5, 1e-3, 0.1, 2.0}) {
      sim.AdvanceTo(t);
      const Vector x = sim.get_context().continuous_state();
      EXPECT_LT((x - exact(t)).cwiseAbs().maxCoeff(), 1e-8) << to_string(kind) << " t = " << t;
    }
    ASSERT_TRUE(sim.linear_solver().has_value());
    EXPECT_EQ(*sim.linear_solver(), LinearSolverKind::kDense);
    EXPECT_GT(sim.stats().jacobian_evals, 0) << to_string(kind);
  }
}

TEST(SimulatorLinearSolver, AutoIsTheDefault) {
  EXPECT_EQ(SimulatorConfig{}.linear_solver, LinearSolverKind::kAuto);
  EXPECT_EQ(to_string(LinearSolverKind::kAuto), "auto");
  EXPECT_EQ(to_string(LinearSolverKind::kBanded), "banded");
}

TEST(SimulatorLinearSolver, AutoPicksBandedForALongChain) {
  const int n = 100;
  const Matrix a = Chain(n);
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kArkodeEsdirk}) {
    const SolverRun autom = Simulate(a, With(LinearSolverKind::kAuto, kind));
    EXPECT_FALSE(autom.before.has_value()) << "decided when the integrator is created";
    ASSERT_TRUE(autom.chosen.has_value());
    EXPECT_EQ(*autom.chosen, LinearSolverKind::kBanded) << to_string(kind);
    // It is the banded solver on the derived band (mu = 0, ml = 1) ...
    SimulatorConfig banded = With(LinearSolverKind::kBanded, kind);
    banded.band_upper = 0;
    banded.band_lower = 1;
    const SolverRun band = Simulate(a, banded);
    EXPECT_EQ(autom.stats.steps, band.stats.steps) << to_string(kind);
    EXPECT_EQ(autom.x, band.x) << to_string(kind);
    // ... plus the sparsity probe, 2 (n + 1) RHS evaluations.
    EXPECT_EQ(autom.stats.rhs_evals, band.stats.rhs_evals + 2 * (n + 1)) << to_string(kind);
    const SolverRun dense = Simulate(a, With(LinearSolverKind::kDense, kind));
    EXPECT_EQ(*dense.chosen, LinearSolverKind::kDense);
    EXPECT_LT((autom.x - dense.x).cwiseAbs().maxCoeff(), 1e-8) << to_string(kind);
  }
}

TEST(SimulatorLinearSolver, AutoPicksDenseForSmallSystemsWithoutProbing) {
  Matrix a(5, 5);
  a.setConstant(0.1);
  a.diagonal() << -1, -10, -100, -1e3, -1e4;
  const SolverRun autom = Simulate(a, With(LinearSolverKind::kAuto));
  ASSERT_TRUE(autom.chosen.has_value());
  EXPECT_EQ(*autom.chosen, LinearSolverKind::kDense);
  const SolverRun dense = Simulate(a, With(LinearSolverKind::kDense));
  EXPECT_EQ(autom.stats.rhs_evals, dense.stats.rhs_evals) << "no probe up to 30 states";
  EXPECT_EQ(autom.x, dense.x);
  // 30 states: still dense, even a chain.
  EXPECT_EQ(*Simulate(Chain(30), With(LinearSolverKind::kAuto)).chosen, LinearSolverKind::kDense);
  // 31 states, tridiagonal-width band (3 diagonals <= 31 / 10): banded.
  EXPECT_EQ(*Simulate(Chain(31, 2), With(LinearSolverKind::kAuto)).chosen, LinearSolverKind::kBanded);
}

TEST(SimulatorLinearSolver, AutoBandLimitIsATenthOfTheStates) {
  // n = 100: 10 diagonals (ml = 9) is banded, 11 (ml = 10) is not.
  const SolverRun narrow = Simulate(Chain(100, 9), With(LinearSolverKind::kAuto), 0.01);
  EXPECT_EQ(*narrow.chosen, LinearSolverKind::kBanded);
  const SolverRun wide = Simulate(Chain(100, 10), With(LinearSolverKind::kAuto), 0.01);
  EXPECT_EQ(*wide.chosen, HaveKlu() ? LinearSolverKind::kKlu : LinearSolverKind::kDense);
  const SolverRun dense = Simulate(Chain(100, 10), With(LinearSolverKind::kDense), 0.01);
  EXPECT_LT((wide.x - dense.x).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SimulatorLinearSolver, AutoPicksKluOrDenseForACoupledSystem) {
  const int n = 40;
  Matrix a = Matrix::Constant(n, n, 0.01);
  for (int i = 0; i < n; ++i) a(i, i) = -std::pow(10.0, 4.0 * i / (n - 1));
  const SolverRun autom = Simulate(a, With(LinearSolverKind::kAuto));
  ASSERT_TRUE(autom.chosen.has_value());
  EXPECT_EQ(*autom.chosen, HaveKlu() ? LinearSolverKind::kKlu : LinearSolverKind::kDense);
  const SolverRun dense = Simulate(a, With(LinearSolverKind::kDense));
  EXPECT_LT((autom.x - dense.x).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SimulatorLinearSolver, NoneWithoutNewtonIteration) {
  for (IntegratorKind kind : {IntegratorKind::kCvodeAdams, IntegratorKind::kArkodeErk}) {
    const SolverRun r = Simulate(-Matrix::Identity(2, 2), With(LinearSolverKind::kAuto, kind));
    EXPECT_FALSE(r.chosen.has_value()) << to_string(kind);
  }
  // Explicit choices are reported as given.
  EXPECT_EQ(*Simulate(Chain(10), With(LinearSolverKind::kBanded)).chosen, LinearSolverKind::kBanded);
  EXPECT_EQ(*Simulate(Chain(10), With(LinearSolverKind::kDense)).chosen, LinearSolverKind::kDense);
}

// ---- Newton settings ------------------------------------------------------------

/// Van der Pol, x'' = mu (1 - x^2) x' - x: stiff and nonlinear for mu = 100.
class VanDerPol : public LeafSystem {
 public:
  explicit VanDerPol(double mu) : LeafSystem("vdp"), mu_(mu) {
    DeclareContinuousState((Vector(2) << 2.0, 0.0).finished());
    DeclareVectorOutputPort("y", 2, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y = c.continuous_state(); });
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    const auto x = c.continuous_state();
    xdot << x[1], mu_ * (1 - x[0] * x[0]) * x[1] - x[0];
  }
  double mu_;
};

SimulatorStats VdpStats(IntegratorKind kind, int iterations, double coefficient, Vector* x = nullptr,
                        double rtol = 1e-6) {
  // Stiff (mu = 100) for the implicit methods, mild (mu = 1) for the others.
  const bool implicit = kind == IntegratorKind::kCvodeBdf || kind == IntegratorKind::kArkodeEsdirk;
  VanDerPol vdp(implicit ? 100.0 : 1.0);
  SimulatorConfig c;
  c.integrator = kind;
  c.rtol = rtol;
  c.atol = rtol * 1e-2;
  c.max_nonlinear_iterations = iterations;
  c.nonlinear_convergence_coefficient = coefficient;
  Simulator sim(vdp, c);
  sim.AdvanceTo(implicit ? 100.0 : 5.0);
  if (x) *x = sim.get_context().continuous_state();
  return sim.stats();
}

void ExpectSameRun(const SimulatorStats& a, const SimulatorStats& b, const std::string& what) {
  EXPECT_EQ(to_string(a), to_string(b)) << what;
}

TEST(SimulatorNewtonSettings, ZeroMeansTheMethodsDefault) {
  // CVODE's defaults are 3 iterations and 0.1 (BDF Newton, Adams fixed point).
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams})
    ExpectSameRun(VdpStats(kind, 0, 0.0), VdpStats(kind, 3, 0.1), to_string(kind));
  // ESDIRK's are ours, 10 and 0.3, not ARKODE's 3 and 0.1.
  ExpectSameRun(VdpStats(IntegratorKind::kArkodeEsdirk, 0, 0.0), VdpStats(IntegratorKind::kArkodeEsdirk, 10, 0.3),
                "esdirk");
  EXPECT_NE(to_string(VdpStats(IntegratorKind::kArkodeEsdirk, 0, 0.0)),
            to_string(VdpStats(IntegratorKind::kArkodeEsdirk, 3, 0.1)));
  // ERK has no nonlinear solver: the settings change nothing.
  ExpectSameRun(VdpStats(IntegratorKind::kArkodeErk, 0, 0.0), VdpStats(IntegratorKind::kArkodeErk, 1, 0.9), "erk");
}

TEST(SimulatorNewtonSettings, SettingsReachTheSolvers) {
  for (IntegratorKind kind :
       {IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams, IntegratorKind::kArkodeEsdirk}) {
    const SimulatorStats base = VdpStats(kind, 0, 0.0);
    // Fewer iterations per nonlinear solve (Newton 2, fixed point 1): more
    // convergence failures.
    const SimulatorStats fewer = VdpStats(kind, kind == IntegratorKind::kCvodeAdams ? 1 : 2, 0.0);
    EXPECT_GT(fewer.nonlinear_convergence_failures, base.nonlinear_convergence_failures) << to_string(kind);
    // A different coefficient changes the run too.
    EXPECT_NE(to_string(VdpStats(kind, 0, 0.02)), to_string(base)) << to_string(kind);
  }
}

TEST(SimulatorNewtonSettings, EsdirkDefaultsKeepItsAccuracy) {
  // Van der Pol mu = 100 at t = 100 (after the first relaxation jump)
  // against a tight BDF run: ESDIRK with its defaults (10, 0.3) is about as
  // accurate as with ARKODE's (3, 0.1) at every tolerance.
  Vector x_ref;
  VdpStats(IntegratorKind::kCvodeBdf, 0, 0.0, &x_ref, 1e-11);
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    Vector ours, arkode;
    VdpStats(IntegratorKind::kArkodeEsdirk, 0, 0.0, &ours, rtol);
    VdpStats(IntegratorKind::kArkodeEsdirk, 3, 0.1, &arkode, rtol);
    const double e_ours = (ours - x_ref).cwiseAbs().maxCoeff();
    const double e_arkode = (arkode - x_ref).cwiseAbs().maxCoeff();
    EXPECT_LT(e_ours, 10 * rtol) << rtol;
    EXPECT_LT(e_ours, 3 * e_arkode + 1e-10) << rtol;
  }
}

}  // namespace
}  // namespace blockwork::simtest
