// Simulator accuracy against closed-form solutions under every integrator,
// and the stiff case where implicit methods must take far fewer steps.
#include "simulator/test_systems.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::simtest {
namespace {

// Max error over the recorded samples of x' = -x, x(0) = 1, on [0, 5].
double DecayError(IntegratorKind kind, double rtol) {
  auto rec = WithRecorder(
      std::make_unique<LinearOde>("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1)), 0.05);
  SimulatorConfig config;
  config.integrator = kind;
  config.rtol = rtol;
  config.atol = rtol * 1e-2;
  Simulator sim(*rec.diagram, config);
  sim.AdvanceTo(5.0);
  double err = 0;
  EXPECT_EQ(rec.recorder->times().size(), 101u);
  for (std::size_t i = 0; i < rec.recorder->times().size(); ++i)
    err = std::max(err, std::abs(rec.recorder->values()[i][0] - std::exp(-rec.recorder->times()[i])));
  return err;
}

// Max error of the oscillator x'' = -w^2 x, x(0) = 1, v(0) = 0 on [0, 10].
double OscillatorError(IntegratorKind kind, double rtol) {
  const double w = 2.0;
  Matrix a(2, 2);
  a << 0, 1, -w * w, 0;
  auto rec = WithRecorder(std::make_unique<LinearOde>("osc", a, Vector::Unit(2, 0)), 0.1);
  SimulatorConfig config;
  config.integrator = kind;
  config.rtol = rtol;
  config.atol = rtol * 1e-2;
  Simulator sim(*rec.diagram, config);
  sim.AdvanceTo(10.0);
  double err = 0;
  for (std::size_t i = 0; i < rec.recorder->times().size(); ++i) {
    const double t = rec.recorder->times()[i];
    err = std::max(err, std::abs(rec.recorder->values()[i][0] - std::cos(w * t)));
    err = std::max(err, std::abs(rec.recorder->values()[i][1] + w * std::sin(w * t)));
  }
  return err;
}

class EachIntegrator : public testing::TestWithParam<IntegratorKind> {};

TEST_P(EachIntegrator, ExponentialDecayErrorShrinksWithTolerance) {
  const double e4 = DecayError(GetParam(), 1e-4);
  const double e6 = DecayError(GetParam(), 1e-6);
  const double e9 = DecayError(GetParam(), 1e-9);
  // Global error of a tolerance-controlled method is within a modest factor
  // of the tolerance; a tenfold margin per two decades is conservative.
  EXPECT_LT(e6, e4 / 10) << to_string(GetParam());
  EXPECT_LT(e9, e6 / 10) << to_string(GetParam());
  EXPECT_LT(e4, 1e-3);
  EXPECT_LT(e9, 1e-7);
}

TEST_P(EachIntegrator, HarmonicOscillatorErrorShrinksWithTolerance) {
  const double e4 = OscillatorError(GetParam(), 1e-4);
  const double e6 = OscillatorError(GetParam(), 1e-6);
  const double e9 = OscillatorError(GetParam(), 1e-9);
  EXPECT_LT(e6, e4 / 10) << to_string(GetParam());
  EXPECT_LT(e9, e6 / 10) << to_string(GetParam());
  EXPECT_LT(e4, 1e-2);  // 5 periods, error grows linearly in time
  EXPECT_LT(e9, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Simulator, EachIntegrator, testing::ValuesIn(kAllIntegrators),
                         [](const testing::TestParamInfo<IntegratorKind>& info) {
                           return to_string(info.param);
                         });

// x1' = -x1, x2' = x1 - 1e6 x2: eigenvalues -1 and -1e6.
SimulatorStats RunStiff(IntegratorKind kind, double* err) {
  Matrix a(2, 2);
  a << -1, 0, 1, -1e6;
  LinearOde ode("stiff", a, Vector::Ones(2));
  SimulatorConfig config;
  config.integrator = kind;
  config.rtol = 1e-6;
  config.atol = 1e-10;
  Simulator sim(ode, config);
  const double tf = 0.2;
  sim.AdvanceTo(tf);
  const double lambda = 1e6;
  const double c = 1.0 - 1.0 / (lambda - 1.0);
  const double x2 = c * std::exp(-lambda * tf) + std::exp(-tf) / (lambda - 1.0);
  const auto x = sim.get_context().continuous_state();
  *err = std::max(std::abs(x[0] - std::exp(-tf)), std::abs(x[1] - x2));
  return sim.stats();
}

TEST(Simulator, StiffSystemImplicitMethodsTakeFarFewerSteps) {
  double err_bdf = 0, err_erk = 0, err_esdirk = 0;
  const SimulatorStats bdf = RunStiff(IntegratorKind::kCvodeBdf, &err_bdf);
  const SimulatorStats erk = RunStiff(IntegratorKind::kArkodeErk, &err_erk);
  const SimulatorStats esdirk = RunStiff(IntegratorKind::kArkodeEsdirk, &err_esdirk);
  // The explicit method is stability-limited to h ~ 3.3e-6 (about 6e4
  // steps over 0.2 s); the implicit ones are accuracy-limited.
  EXPECT_GT(erk.steps, 20000);
  EXPECT_LT(bdf.steps * 50, erk.steps);
  EXPECT_LT(esdirk.steps * 50, erk.steps);
  EXPECT_GT(bdf.jacobian_evals, 0);
  EXPECT_EQ(erk.jacobian_evals, 0);
  EXPECT_LT(err_bdf, 1e-5);
  EXPECT_LT(err_erk, 1e-5);
  EXPECT_LT(err_esdirk, 1e-5);
}

TEST(Simulator, PerStateToleranceAndStepLimitsAreHonoured) {
  // Two identical decays (rtol = 0). The step control uses the norm over
  // all states, so a tight tolerance on one state must cost steps.
  auto run = [](const Vector& atol, double max_step, std::vector<double>* times) {
    auto rec = WithRecorder(std::make_unique<LinearOde>("decay", -Matrix::Identity(2, 2), Vector::Ones(2)), 0);
    SimulatorConfig config;
    config.integrator = IntegratorKind::kArkodeErk;
    config.rtol = 0;
    config.atol = atol[0];
    if (atol[0] != atol[1]) config.atol_per_state = atol;
    config.max_step = max_step;
    Simulator sim(*rec.diagram, config);
    sim.AdvanceTo(2.0);
    *times = rec.recorder->times();
    return std::abs(sim.get_context().continuous_state()[1] - std::exp(-2.0));
  };
  std::vector<double> t_loose, t_mixed, t_capped;
  const double e_loose = run(Vector::Constant(2, 1e-5), 0, &t_loose);
  const double e_mixed = run((Vector(2) << 1e-5, 1e-11).finished(), 0, &t_mixed);
  EXPECT_LT(e_mixed, 1e-9);
  EXPECT_GT(e_loose, 1e-9);
  EXPECT_GT(t_mixed.size(), 2 * t_loose.size());
  run(Vector::Constant(2, 1e-5), 0.05, &t_capped);
  ASSERT_GE(t_capped.size(), 41u);  // at least 2 / max_step steps, none longer
  for (std::size_t i = 1; i < t_capped.size(); ++i) EXPECT_LE(t_capped[i] - t_capped[i - 1], 0.05 * (1 + 1e-12));
}

TEST(Simulator, BandedAndSparseLinearSolversMatchDense) {
  // Heat equation on 30 nodes (tridiagonal), stiff enough to need Newton.
  const int n = 30;
  Matrix a = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = -2 * 400.0;
    if (i > 0) a(i, i - 1) = 400.0;
    if (i + 1 < n) a(i, i + 1) = 400.0;
  }
  Vector x0(n);
  for (int i = 0; i < n; ++i) x0[i] = std::sin(M_PI * (i + 1) / (n + 1));
  // Exact: the first eigenmode decays with the lowest eigenvalue.
  const double lambda = -2 * 400.0 * (1 - std::cos(M_PI / (n + 1)));
  auto run = [&](LinearSolverKind ls, IntegratorKind kind, SimulatorStats* stats, int band) {
    LinearOde ode("heat", a, x0);
    SimulatorConfig config;
    config.integrator = kind;
    config.linear_solver = ls;
    config.band_upper = config.band_lower = band;
    config.rtol = 1e-8;
    config.atol = 1e-10;
    Simulator sim(ode, config);
    sim.AdvanceTo(0.5);
    *stats = sim.stats();
    return Vector(sim.get_context().continuous_state());
  };
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kArkodeEsdirk}) {
    SimulatorStats s_dense, s_band, s_derived, s_klu;
    const Vector dense = run(LinearSolverKind::kDense, kind, &s_dense, 0);
    const Vector band = run(LinearSolverKind::kBanded, kind, &s_band, 1);
    const Vector derived = run(LinearSolverKind::kBanded, kind, &s_derived, -1);
    EXPECT_LT((dense - x0 * std::exp(lambda * 0.5)).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((band - dense).cwiseAbs().maxCoeff(), 1e-8) << to_string(kind);
    EXPECT_LT((derived - dense).cwiseAbs().maxCoeff(), 1e-8) << to_string(kind);
    // A tridiagonal difference Jacobian costs 3 RHS evaluations, a dense one 30.
    EXPECT_LT(s_band.rhs_evals + 20 * s_band.jacobian_evals, s_dense.rhs_evals) << to_string(kind);
    // The derived bandwidth is the same band: it costs only the 2 x 31
    // evaluations of the sparsity probe more.
    EXPECT_EQ(s_derived.rhs_evals, s_band.rhs_evals + 62) << to_string(kind);
    try {
      const Vector klu = run(LinearSolverKind::kKlu, kind, &s_klu, -1);
      EXPECT_LT((klu - dense).cwiseAbs().maxCoeff(), 1e-8) << to_string(kind);
      EXPECT_GT(s_klu.jacobian_evals, 0) << to_string(kind);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr("without KLU"));
    }
  }
}

}  // namespace
}  // namespace blockwork::simtest
