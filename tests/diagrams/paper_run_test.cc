// Runs of the paper's closed loop: a short nominal regression against a
// quasi-static analytic prediction, the claims that hold, determinism, and
// what the ablations must show (docs/model.md §11).
#include <blockwork/diagrams/paper_run.h>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <cstring>

namespace blockwork::diagrams {
namespace {

RunResult RunVariant(const std::string& variant, double t_final) {
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = variant;
  RunOptions r;
  r.t_final = t_final;
  return RunClosedLoop(o, r);
}

const std::vector<double>& RowAt(const Trace& trace, double t) {
  const int ct = trace.column("t");
  for (const auto& row : trace.rows)
    if (std::abs(row[ct] - t) < 1e-9) return row;
  throw Error("no trace row at t = " + std::to_string(t));
}

// One 2 s nominal run shared by the regression tests (about 1 s of wall time).
class NominalRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { result_ = new RunResult(RunVariant("nominal", 2.0)); }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static RunResult* result_;
};
RunResult* NominalRun::result_ = nullptr;

TEST_F(NominalRun, CompletesWithTheTraceAt1kHz) {
  const RunResult& r = *result_;
  ASSERT_TRUE(r.completed) << r.status;
  EXPECT_EQ(r.status, "completed");
  EXPECT_DOUBLE_EQ(r.t_reached, 2.0);
  ASSERT_EQ(r.trace.rows.size(), 2001u);  // t = 0, 1 ms, ..., 2 s
  const int ct = r.trace.column("t");
  for (size_t k = 0; k < r.trace.rows.size(); k += 250) EXPECT_NEAR(r.trace.rows[k][ct], 1e-3 * k, 1e-12);
  for (const char* c : {"t", "q1", "q2", "theta1", "theta2", "thetadot1", "thetadot2", "tau_j1", "tau_j2",
                        "tau_j_dot1", "tau_j_dot2", "x", "y", "x_d", "y_d", "F_d", "f_n", "f_t", "x1_hat1",
                        "x1_hat2", "x2_hat1", "x2_hat2", "u1", "u2", "mu", "mu_hat", "p_hat1", "p_hat2",
                        "p_hat3", "p_hat4", "p_hat5"})
    EXPECT_TRUE(r.trace.has_column(c)) << c;
  // Every nominal signal is present and finite.
  for (const auto& row : r.trace.rows)
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
  // The 2 s run's events: 6 witness crossings (contact, the friction
  // estimator's guard switches), no breakpoint before t1 = 2.5 s; 10,104 steps.
  EXPECT_EQ(r.stats.witness_events, 6);
  EXPECT_EQ(r.stats.breakpoints, 0);
  EXPECT_NEAR(static_cast<double>(r.stats.steps), 10104.0, 0.05 * 10104.0);
}

TEST_F(NominalRun, StartsAtTheSpecInitialCondition) {
  const Trace& tr = result_->trace;
  const auto& row0 = RowAt(tr, 0.0);
  // docs/model.md §9: q(0) from the elbow-up inverse kinematics of (0.40, −0.40).
  EXPECT_NEAR(row0[tr.column("q1")], -1.5206548625, 1e-9);
  EXPECT_NEAR(row0[tr.column("q2")], 1.6246501056, 1e-9);
  EXPECT_NEAR(row0[tr.column("tau_j1")], 64.5497, 1e-4);  // τ_j(0) = G(q(0))
  EXPECT_NEAR(row0[tr.column("tau_j2")], 55.6149, 1e-4);
  EXPECT_NEAR(row0[tr.column("f_n")], 0.0, 1e-12);
  // p̂(0) = 0.8 p (docs/model.md §5): p4 = 0.8 · 178.26732.
  EXPECT_NEAR(row0[tr.column("p_hat4")], 0.8 * 178.26732, 1e-9);
}

// The tool's steady force error is set by the 20 % link-parameter error:
// quasi-statically τ_md ≈ τ_j ≈ G + Jᵀ F_s, and τ_md = Ĝ + Jᵀ(−R s' + F_n + F̂_t)
// with Ĝ from p̂, so −Jᵀ R s' = G − Ĝ, e ≈ s'/Λ_r and (docs/model.md §2, §4)
// f_n − F_d = K_s (y − y_d) = −K_s/(R Λ_r) [J⁻ᵀ (G − Ĝ)]_y.
// Neglected: inertial and Coriolis terms (ẍ_d ≤ 0.9 m/s², a few N m against
// ~12 N m of gravity deficit) and the torque loop's lag; they bound the
// agreement to a few per cent (3 % seen), so the test allows 6 %.
TEST_F(NominalRun, ForceErrorMatchesTheQuasiStaticPrediction) {
  const Trace& tr = result_->trace;
  const robot::ArmGeometry g;
  for (double t : {1.0, 1.5, 2.0}) {
    const auto& row = RowAt(tr, t);
    const robot::Vec2 q(row[tr.column("q1")], row[tr.column("q2")]);
    const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
    const double p4 = row[tr.column("p_hat4")], p5 = row[tr.column("p_hat5")];
    const robot::Vec2 g_hat(p4 * c1 + p5 * c12, p5 * c12);  // gravity columns of Y p̂
    const robot::Vec2 dG = robot::Gravity(g, q) - g_hat;
    const robot::Vec2 f = robot::Jacobian(g, q).transpose().lu().solve(dG);
    const double predicted = -100.0 / (50.0 * 250.0) * f(1);
    const double measured = row[tr.column("f_n")] - row[tr.column("F_d")];
    EXPECT_NEAR(measured, predicted, 0.06 * std::abs(predicted)) << "t = " << t;
    EXPECT_LT(measured, -0.2);  // pushes ~0.23 N too hard: 11 % of |a_f|, not the paper's 0.1 %
  }
}

// Regression values of this 2 s run. x_err and force_err agree to 6 digits
// between rtol 1e-6, 1e-7 and 1e-8, tau_dot_err's peak to 0.3 %; the bands
// below (2 %, 5 % for the peak) are far above solver noise and catch any
// change of the model or the wiring.
TEST_F(NominalRun, MetricsRegression) {
  const Metrics m = ComputeMetrics(result_->trace);
  EXPECT_NEAR(m.x_err.max_1_10, 6.802e-4, 0.02 * 6.802e-4);   // [m], over t ∈ [1, 2]
  EXPECT_NEAR(m.x_err.rms_1_10, 5.891e-4, 0.02 * 5.891e-4);
  EXPECT_NEAR(m.force_err.max_1_10, 0.23465, 0.02 * 0.23465);  // [N]
  EXPECT_NEAR(m.force_err.rms_1_10, 0.23397, 0.02 * 0.23397);
  EXPECT_NEAR(m.tau_dot_err.max_1_10, 0.0882, 0.05 * 0.0882);  // [N m/s]
  EXPECT_NEAR(m.tau_dot_err.rms_1_10, 0.02694, 0.05 * 0.02694);
  // The paper's observer claim holds: |x̂₂ − τ̇_j| < δ = 0.1 after convergence.
  EXPECT_LT(m.tau_dot_err.max_1_10, 0.1);
  // The start transient (docs/results.md, "Transients that are real"): |u| ~ 1e6 N m at t = 0.
  EXPECT_GT(m.max_abs_u, 5e5);
  // After it, the motors work at gravity scale (≤ ~1e3 N m at velocity reversals).
  EXPECT_LT(m.max_abs_u_1_10, 5e3);
  // The friction estimate follows μ(s) while sliding.
  ASSERT_TRUE(m.mu_err.available);
  EXPECT_LT(m.mu_err.rms_1_10, 0.01);
}

bool BitIdentical(const Trace& a, const Trace& b) {
  if (a.columns != b.columns || a.rows.size() != b.rows.size()) return false;
  for (size_t k = 0; k < a.rows.size(); ++k)
    if (std::memcmp(a.rows[k].data(), b.rows[k].data(), a.rows[k].size() * sizeof(double)) != 0) return false;
  return true;
}

TEST(PaperRun, TwoRunsGiveBitIdenticalTraces) {
  const RunResult a = RunVariant("nominal", 0.3), b = RunVariant("nominal", 0.3);
  ASSERT_TRUE(a.completed && b.completed);
  EXPECT_TRUE(BitIdentical(a.trace, b.trace));
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  // Also with the (seeded) torque-sensor noise.
  const RunResult n1 = RunVariant("torque_sensor_noise_capped", 0.01), n2 = RunVariant("torque_sensor_noise_capped", 0.01);
  ASSERT_TRUE(n1.completed) << n1.status;
  EXPECT_TRUE(BitIdentical(n1.trace, n2.trace));
  // ...and the noise is really there: τ_j,meas ≠ τ_j.
  const auto& row = RowAt(n1.trace, 0.005);
  EXPECT_NE(row[n1.trace.column("tau_j_meas1")], row[n1.trace.column("tau_j1")]);
}

// The paper's reason for the joint torque loop: without it the flexible
// joints are not controlled and the tool tracking is lost.
TEST(PaperRun, RigidControlOnlyIsWorseThanNominal) {
  const double horizon = 0.5;
  const RunResult rigid = RunVariant("rigid_control_only", horizon);
  const RunResult nominal = RunVariant("nominal", horizon);
  ASSERT_TRUE(nominal.completed);
  EXPECT_TRUE(rigid.diverged) << rigid.status;  // diverges at ≈ 0.39 s
  EXPECT_LT(rigid.t_reached, horizon);
  EXPECT_EQ(rigid.status.rfind("diverged at t = ", 0), 0u) << rigid.status;
  const Metrics mr = ComputeMetrics(rigid.trace), mn = ComputeMetrics(nominal.trace);
  EXPECT_GT(mr.x_err.max_all, 100.0 * mn.x_err.max_all);
}

// docs/model.md §11 (no_observer): a derivative filter on τ_j with
// ω_f = 1000 rad/s destabilizes the torque loop; ω_f = 5e4 rad/s (above
// ≈ 2.4e4) does not.
TEST(PaperRun, NoObserverNeedsAFastFilter) {
  const RunResult slow = RunVariant("no_observer_slow_filter", 0.05);
  EXPECT_TRUE(slow.diverged) << slow.status;
  EXPECT_LT(slow.t_reached, 0.05);
  const RunResult fast = RunVariant("no_observer", 0.05);
  EXPECT_TRUE(fast.completed) << fast.status;
}

// docs/model.md §7, §11 (torque_sensor_noise): under torque-sensor noise the
// uncapped observer diverges within milliseconds; capping |u − x_1| at T_m
// keeps it bounded.
TEST(PaperRun, NoiseDivergesUncappedButNotCapped) {
  const RunResult uncapped = RunVariant("torque_sensor_noise", 0.02);
  EXPECT_TRUE(uncapped.diverged) << uncapped.status;
  EXPECT_LT(uncapped.t_reached, 0.01);
  const RunResult capped = RunVariant("torque_sensor_noise_capped", 0.02);
  EXPECT_TRUE(capped.completed) << capped.status;
}

TEST(PaperRun, MetricsOfASyntheticTrace) {
  // |x − x_d| = 1 for t < 1, 3 for t ≥ 1 s, on t = 0, 0.5, ..., 2.
  Trace tr;
  tr.columns = TraceColumns();
  for (int k = 0; k <= 4; ++k) {
    std::vector<double> row(tr.columns.size(), 0.0);
    row[tr.column("t")] = 0.5 * k;
    row[tr.column("x")] = (k < 2) ? 1.0 : 3.0;
    row[tr.column("x2_hat1")] = std::nan("");
    row[tr.column("x2_hat2")] = std::nan("");
    tr.rows.push_back(row);
  }
  const Metrics m = ComputeMetrics(tr);
  EXPECT_DOUBLE_EQ(m.x_err.max_all, 3.0);
  EXPECT_DOUBLE_EQ(m.x_err.rms_all, std::sqrt((1 + 1 + 9 + 9 + 9) / 5.0));
  EXPECT_DOUBLE_EQ(m.x_err.max_1_10, 3.0);
  EXPECT_DOUBLE_EQ(m.x_err.rms_1_10, 3.0);
  EXPECT_FALSE(m.tau_dot_err.available);  // a variant without x̂₂
  EXPECT_TRUE(std::isnan(m.tau_dot_err.rms_all));
}

}  // namespace
}  // namespace blockwork::diagrams
