// Tests of FrictionMRAC (docs/model.md §8, paper eq. 14 made consistent).
#include <blockwork/blocks/robot/friction_mrac.h>

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"
#include "support/evaluation_allocations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace blockwork::robot {
namespace {

TEST(FrictionMRAC, ValidatesParameters) {
  FrictionMracParams p;
  p.rho_f = 0.0;
  const std::string msg = test::ErrorOf([&] { FrictionMRAC m(p, "mrac"); });
  EXPECT_NE(msg.find("FrictionMRAC 'mrac'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rho_f"), std::string::npos) << msg;
  p = {};
  p.v_min = 2e-3;  // < 3 ε_v with the tanh sign: μ_m would read low
  EXPECT_THROW(FrictionMRAC(p, "mrac"), Error);
  p.sign_mode = SignMode::kExact;
  EXPECT_NO_THROW(FrictionMRAC(p, "mrac"));
  p = {};
  p.f_min = 0.0;
  EXPECT_THROW(FrictionMRAC(p, "mrac"), Error);
  p = {};
  p.k_hat0 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(test::ErrorOf([&] { FrictionMRAC m(p, "mrac"); }),
            "FrictionMRAC 'mrac': parameter 'k_hat0' is inf; expected a finite value");
}

TEST(FrictionMRAC, PortsStateAndFeedthrough) {
  FrictionMRAC m;
  EXPECT_TRUE(m.get_output_port("mu_hat").feedthrough().empty());
  const OutputPort& ft = m.get_output_port("Ft_hat");
  EXPECT_TRUE(ft.HasDirectFeedthrough(m.xd_port()));
  EXPECT_TRUE(ft.HasDirectFeedthrough(m.f_s_port()));
  EXPECT_FALSE(ft.HasDirectFeedthrough(m.xdd_port()));
  EXPECT_FALSE(ft.HasDirectFeedthrough(m.s_r_prime_port()));
  auto c = m.CreateDefaultContext();
  EXPECT_EQ(c->continuous_state()(0), 0.1);
  EXPECT_EQ(c->continuous_state()(1), 1.0);
  EXPECT_EQ(c->continuous_state()(2), 0.5);
  EXPECT_EQ(c->continuous_state()(3), 5.0);
}

std::unique_ptr<Context> FixedContext(const FrictionMRAC& m, double nu, double nu_dot, double f_t,
                                      double f_n, double s_x) {
  auto c = m.CreateDefaultContext();
  c->FixInputPortValue(m.xd_port(), Vec2(nu, 0.3));
  c->FixInputPortValue(m.xdd_port(), Vec2(nu_dot, -0.2));
  c->FixInputPortValue(m.f_s_port(), Vec2(f_t, f_n));
  c->FixInputPortValue(m.s_r_prime_port(), Vec2(s_x, 0.7));
  return c;
}

TEST(FrictionMRAC, FrozenWithoutLoadOrSpeedAndNeverDivides) {
  FrictionMRAC m;
  const double tiny = std::numeric_limits<double>::denorm_min();
  struct Case {
    double nu, f_t, f_n;
  };
  // No load, a denormal load, a load at the threshold, a sub-threshold load;
  // zero speed, a speed at the threshold, a sub-threshold speed.
  for (const Case& k : {Case{0.1, 0.0, 0.0}, Case{0.1, 0.03, -tiny}, Case{0.1, 0.0, -0.05},
                        Case{0.1, 0.001, -0.01}, Case{0.0, 0.4, -2.0}, Case{5e-3, 0.4, -2.0},
                        Case{-4e-3, -0.3, -2.0}}) {
    auto c = FixedContext(m, k.nu, 3.0, k.f_t, k.f_n, 0.5);
    EXPECT_FALSE(m.IsAdapting(*c));
    const Vector d = test::Derivatives(m, *c);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(d(i), 0.0) << "nu " << k.nu << " f_n " << k.f_n;
    const Vector ft = m.get_output_port("Ft_hat").Eval(*c);
    EXPECT_TRUE(ft.allFinite());
    EXPECT_TRUE(m.get_output_port("mu_hat").Eval(*c).allFinite());
  }
  // F̂_t vanishes with the load.
  auto c0 = FixedContext(m, 0.1, 0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(m.get_output_port("Ft_hat").Eval(*c0).norm(), 0.0);
  // Just above both thresholds it adapts.
  auto c1 = FixedContext(m, 5.1e-3, 3.0, 0.01, -0.051, 0.0);
  EXPECT_TRUE(m.IsAdapting(*c1));
  EXPECT_NE(test::Derivatives(m, *c1)(0), 0.0);
}

TEST(FrictionMRAC, EstimatedForceUsesSharedSignFunction) {
  FrictionMracParams p;
  FrictionMRAC m(p);
  auto c = FixedContext(m, -2e-3, 0.0, 0.0, -3.0, 0.0);
  const Vector ft = m.get_output_port("Ft_hat").Eval(*c);
  EXPECT_DOUBLE_EQ(ft(0), 0.1 * 3.0 * SignFunction(SignMode::kTanh, -2e-3, 1e-3));
  EXPECT_DOUBLE_EQ(ft(0), 0.1 * 3.0 * std::tanh(-2.0));
  EXPECT_EQ(ft(1), 0.0);
  p.sign_mode = SignMode::kExact;
  FrictionMRAC exact(p);
  auto ce = FixedContext(exact, -2e-3, 0.0, 0.0, -3.0, 0.0);
  EXPECT_DOUBLE_EQ(exact.get_output_port("Ft_hat").Eval(*ce)(0), -0.3);
}

// The update law is built so that, with μ_m = μ (the true coefficient) and
// dμ/dt = ṡ (λ + ρ s − k μ),
//   d/dt [½ μ̃² + ½ ρ_f (λ̃² + ρ̃² + k̃²)] = −(η + |k̂ṡ| + k̂ṡ) μ̃² − μ̃ w sgn(ν) s'_x,
// whose last term cancels the controller's s'ᵀ(F̂_t − F_t) = s'_x w sgn(ν) μ̃
// (docs/model.md §8). Check the identity at arbitrary estimates.
TEST(FrictionMRAC, UpdateLawMakesLyapunovDerivativeExact) {
  const StribeckFrictionParams fp;  // the true friction
  FrictionMracParams p;
  p.sign_mode = SignMode::kExact;
  FrictionMRAC m(p);
  const double lambda = fp.lambda(), rho = fp.rho, k = fp.k;
  for (double nu : {0.12, -0.07}) {
    for (double nu_dot : {0.8, -1.3}) {
      const double s = std::abs(nu), w = 2.5;
      const double mu = FrictionCoefficient(fp, s);
      const double s_x = 0.04;
      auto c = FixedContext(m, nu, nu_dot, mu * w * (nu > 0 ? 1 : -1), -w, s_x);
      const Vector x = (Vector(4) << 0.31, 0.9, 0.2, 7.0).finished();
      c->get_mutable_continuous_state() = x;
      const Vector d = test::Derivatives(m, *c);
      const double s_dot = (nu > 0 ? 1.0 : -1.0) * nu_dot;
      const double mu_dot = s_dot * (lambda + rho * s - k * mu);
      const double mu_err = x(0) - mu;
      const double v_dot = mu_err * (d(0) - mu_dot) +
                           p.rho_f * ((x(1) - lambda) * d(1) + (x(2) - rho) * d(2) + (x(3) - k) * d(3));
      const double expected = -(p.eta + std::abs(x(3) * s_dot) + x(3) * s_dot) * mu_err * mu_err -
                              mu_err * w * (nu > 0 ? 1.0 : -1.0) * s_x;
      EXPECT_NEAR(v_dot, expected, 1e-12 * (1.0 + std::abs(expected))) << nu << " " << nu_dot;
      // The closed form really solves the differential form (the identity
      // above relies on it): dμ/ds = ρ/k − k (μ_s − μ_c) e^(−ks) = λ + ρ s − k μ.
      const double h = 1e-6;
      const double dmu_ds = (FrictionCoefficient(fp, s + h) - FrictionCoefficient(fp, s - h)) / (2 * h);
      EXPECT_NEAR(dmu_ds, lambda + rho * s - k * mu, 1e-8);
    }
  }
}

// An MRAC driven by synthetic sliding: ẋ = (ν(t), 0), ẍ = (ν̇(t), 0), a
// sensor that reads the true friction F_s = [μ(|ν|) w sgn(ν), −w] for the
// load w, and s'_r = 0.
struct SlidingRig {
  std::unique_ptr<Diagram> diagram;
  const FrictionMRAC* mrac;
};
SlidingRig SyntheticSliding(const char* name, const FrictionMracParams& p, const StribeckFrictionParams& fp,
                            std::function<double(double)> nu, std::function<double(double)> nu_dot, double w) {
  DiagramBuilder b(name);
  using WF = TimeFunctionSource::WritingFunction;
  auto* xd = b.AddSystem<TimeFunctionSource>(2, WF([nu](double t, VectorRef y) { y = Vec2(nu(t), 0.0); }), "xd");
  auto* xdd = b.AddSystem<TimeFunctionSource>(2, WF([nu_dot](double t, VectorRef y) { y = Vec2(nu_dot(t), 0.0); }), "xdd");
  auto* fs = b.AddSystem<TimeFunctionSource>(2, WF([nu, fp, w](double t, VectorRef y) {
    const double v = nu(t);
    y = Vec2(FrictionCoefficient(fp, std::abs(v)) * w * SignFunction(fp.sign_mode, v, fp.eps_v), -w);
  }), "F_s");
  auto* sr = b.AddSystem<TimeFunctionSource>(2, WF([](double, VectorRef y) { y.setZero(); }), "s_r");
  auto* m = b.AddSystem<FrictionMRAC>(p, "mrac");
  b.Connect(xd->get_output_port(), m->get_input_port("xd"));
  b.Connect(xdd->get_output_port(), m->get_input_port("xdd"));
  b.Connect(fs->get_output_port(), m->get_input_port("F_s"));
  b.Connect(sr->get_output_port(), m->get_input_port("s_r_prime"));
  return {b.Build(), m};
}

// Synthetic sliding: ν(t) = 0.1 + 0.08 sin(3t) > 0 (no reversal), w = 2 N,
// the sensor reads the true friction F_s = [μ(s) w sgn(ν), −w], s'_r = 0.
// With μ_m = μ (tanh(ν/ε_v) = 1 to 1e-17 for s ≥ 0.02) the estimator's
// V_fr = ½ μ̃² + ½ ρ_f ‖θ̃‖² (θ = (λ, ρ, k)) never increases, so
// ‖θ̃(t)‖ ≤ B = sqrt(μ̃(0)²/ρ_f + ‖θ̃(0)‖²), and
//   dμ̃/dt = −(η + |k̂ṡ| + k̂ṡ) μ̃ + ṡ (λ̃ + ρ̃ s − k̃ μ)
// gives, after the e^(−ηt) transient, |μ̃| ≤ max|ṡ| · B · max‖(1, s, μ)‖ / η.
TEST(FrictionMRAC, EstimateConvergesToTrueFrictionWithinLyapunovBound) {
  const StribeckFrictionParams fp;
  FrictionMracParams p;
  auto nu_of = [](double t) { return 0.1 + 0.08 * std::sin(3.0 * t); };
  const SlidingRig rig =
      SyntheticSliding("mrac_test", p, fp, nu_of, [](double t) { return 0.24 * std::cos(3.0 * t); }, 2.0);
  const Diagram* d = rig.diagram.get();
  const FrictionMRAC* m = rig.mrac;

  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  config.max_step = 5e-3;
  Simulator sim(*d, config);
  const double lambda = fp.lambda();
  auto lyap = [&](const ConstVectorMap& x, double t) {
    const double mu_err = x(0) - FrictionCoefficient(fp, nu_of(t));
    return 0.5 * mu_err * mu_err +
           0.5 * p.rho_f * ((x(1) - lambda) * (x(1) - lambda) + (x(2) - fp.rho) * (x(2) - fp.rho) +
                            (x(3) - fp.k) * (x(3) - fp.k));
  };
  const ConstVectorMap x0 = sim.get_mutable_context().GetSubsystemContext(*m).continuous_state();
  const double mu_err0 = x0(0) - FrictionCoefficient(fp, nu_of(0.0));
  const double theta0_sq = std::pow(x0(1) - lambda, 2) + std::pow(x0(2) - fp.rho, 2) + std::pow(x0(3) - fp.k, 2);
  const double v0 = lyap(x0, 0.0);
  const double big_b = std::sqrt(mu_err0 * mu_err0 / p.rho_f + theta0_sq);
  const double reg_max = std::sqrt(1.0 + 0.18 * 0.18 + 0.2 * 0.2);  // s ≤ 0.18, μ ≤ μ_s = 0.2
  const double mu_bound = 0.24 * big_b * reg_max / p.eta;

  double v_prev = v0, max_increase = 0, max_err_late = 0, v_end = v0, max_qs = 0, max_qs_dev = 0;
  const double t_late = 0.2, t_final = 20.0;  // e^(−η t_late) |μ̃(0)| = 2e-10
  sim.set_monitor([&](const Context& root) {
    const double t = root.time();
    const ConstVectorMap x = root.GetSubsystemContext(*m).continuous_state();
    const double v = lyap(x, t);
    max_increase = std::max(max_increase, v - v_prev);
    v_prev = v_end = v;
    const double s = nu_of(t), mu = FrictionCoefficient(fp, s);
    const double err = x(0) - mu;
    // Quasi-static μ̃ for the current estimates: the drive over the decay rate.
    const double s_dot = 0.24 * std::cos(3.0 * t);
    const double drive = s_dot * ((x(1) - lambda) + (x(2) - fp.rho) * s - (x(3) - fp.k) * mu);
    const double qs = drive / (p.eta + std::abs(x(3) * s_dot) + x(3) * s_dot);
    if (t >= t_late) {
      max_err_late = std::max(max_err_late, std::abs(err));
      max_qs = std::max(max_qs, std::abs(qs));
      max_qs_dev = std::max(max_qs_dev, std::abs(err - qs));
    }
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(t_final);
  ASSERT_FALSE(r.stopped_early) << r.stop_reason;
  EXPECT_LE(max_increase, 1e-9 * v0);  // V_fr non-increasing (integration noise only)
  EXPECT_LT(v_end, v0);
  EXPECT_LE(max_err_late, mu_bound) << "bound " << mu_bound;  // 0.0126 (docs/model.md §8)
  // Sharper: μ̃ follows its quasi-static value ṡ (λ̃ + ρ̃ s − k̃ μ)/(η + …) up
  // to the lag of a first-order filter of rate η = 100 on a drive of 3 rad/s
  // (≈ 3 %). The measured |μ̃|, and why λ̂, ρ̂, k̂ hardly move (the estimator
  // learns μ, not θ), are in docs/model.md §8.
  EXPECT_LE(max_qs_dev, 0.1 * max_qs) << max_qs_dev << " vs " << max_qs;
  EXPECT_GT(max_qs, 1e-4);
  EXPECT_LT(max_err_late, 1e-3);
}

}  // namespace
}  // namespace blockwork::robot

namespace blockwork::robot {
namespace {

// Velocity reversals: ν(t) = 0.2 sin(2t) crosses zero every π/2 s. Around each
// crossing (s ≤ v_min) the estimates are frozen exactly; elsewhere μ̂ tracks μ
// within the Lyapunov bound of the test above with max|ṡ| = 0.4 m/s².
TEST(FrictionMRAC, FreezesThroughVelocityReversals) {
  const StribeckFrictionParams fp;
  FrictionMracParams p;
  const SlidingRig rig = SyntheticSliding(
      "mrac_reversal", p, fp, [](double t) { return 0.2 * std::sin(2.0 * t); },
      [](double t) { return 0.4 * std::cos(2.0 * t); }, 1.5);
  const Diagram* d = rig.diagram.get();
  const FrictionMRAC* m = rig.mrac;
  SimulatorConfig config;
  config.max_step = 2e-3;
  Simulator sim(*d, config);
  const double mu_bound = 0.4 * 5.07 * 1.04 / p.eta;  // B ≈ 5.07 as above (w only scales F_t)
  int frozen_steps = 0;
  double max_err = 0, max_frozen_drift = 0;
  bool prev_frozen = false;
  double prev_mu_hat = 0;
  sim.set_monitor([&](const Context& root) {
    const Context& mc = root.GetSubsystemContext(*m);
    const ConstVectorMap x = mc.continuous_state();
    EXPECT_TRUE(x.allFinite());
    const bool frozen = !m->IsAdapting(mc);
    if (frozen) {
      ++frozen_steps;
      if (prev_frozen) max_frozen_drift = std::max(max_frozen_drift, std::abs(x(0) - prev_mu_hat));
    }
    const double s = std::abs(0.2 * std::sin(2.0 * root.time()));
    if (root.time() > 0.2 && s > 0.05) max_err = std::max(max_err, std::abs(x(0) - FrictionCoefficient(fp, s)));
    prev_frozen = frozen;
    prev_mu_hat = x(0);
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(5.0);  // three reversals
  ASSERT_FALSE(r.stopped_early) << r.stop_reason;
  EXPECT_GT(frozen_steps, 50);  // every band is crossed in several steps
  // While frozen the derivative is exactly 0, and the witnesses restart the
  // integrator at the band's edges, so μ̂ stays put; what is left is the
  // first step after the restart, taken from the edge point where the guard
  // is still (by rounding) open. Without the witnesses BDF history carries
  // drift into the band (both measured in docs/model.md §8).
  EXPECT_LE(max_frozen_drift, 1e-7);
  EXPECT_GE(sim.stats().witness_events, 6);  // entering and leaving at 3 reversals
  EXPECT_LE(max_err, mu_bound) << "bound " << mu_bound;  // the Lyapunov bound, 0.021
  EXPECT_LT(max_err, 2.5e-3);  // and what it achieves (measured in docs/model.md §8)
}


using test::CountEvaluationAllocations;

TEST(FrictionMRAC, EvaluationDoesNotAllocate) {
  FrictionMRAC m;
  auto c = FixedContext(m, 0.1, 0.5, 0.3, -2.0, 0.01);
  ASSERT_TRUE(m.IsAdapting(*c));
  EXPECT_EQ(m.witness_functions().size(), 2u);
  EXPECT_EQ(CountEvaluationAllocations(m, *c), 0);
}

}  // namespace
}  // namespace blockwork::robot
