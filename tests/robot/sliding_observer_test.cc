// Tests of SlidingObserver (docs/model.md §7, paper eqs. 36–51).
#include <blockwork/blocks/robot/sliding_observer.h>

#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"
#include "support/evaluation_allocations.h"

#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::robot {
namespace {

TEST(SlidingObserver, ValidatesParameters) {
  auto error = [](const SlidingObserverParams& p) {
    return test::ErrorOf([&] { SlidingObserver o(p, "obs"); });
  };
  const std::string obs = "SlidingObserver 'obs': parameter ";
  SlidingObserverParams p;
  p.phi = 0.5;
  EXPECT_EQ(error(p), obs + "'phi' is 0.5; expected a finite value >= 1");
  p.phi = 1.0;  // the bound itself is allowed
  EXPECT_EQ(error(p), "(no error)");
  p = {};
  p.d_a = Vec2(0.002, 0.02);  // box would contain A ≤ 0
  EXPECT_EQ(error(p), obs + "'d_a' is [0.002, 0.02]; expected every entry < a_hat = [0.012, 0.012] "
                            "(entry 1 is not; A must stay positive)");
  p = {};
  p.d_h = Vec2(1.2, 0.0);  // box would contain H_m = 0
  EXPECT_EQ(error(p), obs + "'d_h' is [1.2, 0]; expected every entry < h_m_hat = [1.2, 1.2] "
                            "(entry 0 is not; H_m must stay positive)");
  p = {};
  p.delta = 0.0;
  EXPECT_EQ(error(p), obs + "'delta' is 0; expected a finite value > 0");
  p = {};
  p.gamma_1(1) = 0.0;
  EXPECT_EQ(error(p), obs + "'gamma_1' is [20, 0]; expected every entry finite and > 0 (entry 1 is not)");
  p = {};
  p.c_u = -1.0;
  EXPECT_EQ(error(p), obs + "'c_u' is -1; expected a value >= 0 (inf allowed)");
  p.c_u = 10.0;  // the noise ablation's cap
  EXPECT_EQ(error(p), "(no error)");
  p = {};
  p.eps_o = 0.0;  // the exact sign
  p.k1 = 0.0;
  p.lambda_0.setZero();
  EXPECT_EQ(error(p), "(no error)");
}

TEST(SlidingObserver, DerivedUncertaintyBounds) {
  SlidingObserver o;
  // D_Ainv = max |1/Â − 1/A|, A ∈ [0.0098, 0.0142]: at A = 0.0098,
  // 1/0.0098 − 1/0.012 = 18.70748...
  EXPECT_NEAR(o.bounds().d_ainv(0), 1.0 / 0.0098 - 1.0 / 0.012, 1e-10);
  EXPECT_NEAR(o.bounds().d_ainv(0), 18.707, 1e-3);
  // D_K = max |K̂ − H/A| over H ∈ [0.98, 1.42], A ∈ [0.0098, 0.0142]:
  // at H = 1.42, A = 0.0098: 144.898 − 100 = 44.898...
  EXPECT_NEAR(o.bounds().d_k(1), 1.42 / 0.0098 - 100.0, 1e-10);
  EXPECT_NEAR(o.bounds().d_k(1), 44.898, 1e-3);
  EXPECT_NEAR(o.k_j_hat()(0), 100.0, 1e-12);
  // Brute force over the box: no point exceeds the derived bounds, and the
  // bounds are attained (to the grid resolution).
  double max_ainv = 0, max_k = 0;
  for (int i = 0; i <= 100; ++i) {
    const double a = 0.0098 + 0.0044 * i / 100.0;
    max_ainv = std::max(max_ainv, std::abs(1.0 / 0.012 - 1.0 / a));
    for (int j = 0; j <= 100; ++j) {
      const double h = 0.98 + 0.44 * j / 100.0;
      max_k = std::max(max_k, std::abs(100.0 - h / a));
    }
  }
  EXPECT_LE(max_ainv, o.bounds().d_ainv(0) + 1e-12);
  EXPECT_LE(max_k, o.bounds().d_k(0) + 1e-12);
  EXPECT_NEAR(max_ainv, o.bounds().d_ainv(0), 1e-9);
  EXPECT_NEAR(max_k, o.bounds().d_k(0), 1e-9);
}

TEST(SlidingObserver, PortsFeedthroughAndFixedInputDerivatives) {
  SlidingObserverParams p;
  SlidingObserver o(p);
  EXPECT_TRUE(o.get_output_port("x1_hat").feedthrough().empty());
  EXPECT_TRUE(o.get_output_port("x2_hat").feedthrough().empty());
  EXPECT_EQ(o.num_continuous_states(), 4);

  auto c = o.CreateDefaultContext();
  const Vec2 x1(30.0, -8.0), u(55.0, -20.0), qdd(1.5, -0.5);
  c->FixInputPortValue(o.tau_j_port(), x1);
  c->FixInputPortValue(o.u_port(), u);
  c->FixInputPortValue(o.qdd_port(), qdd);
  o.RunInitializationEvents(*c);
  EXPECT_EQ(c->continuous_state()(0), 30.0);
  EXPECT_EQ(c->continuous_state()(1), -8.0);
  EXPECT_EQ(c->continuous_state().tail(2).norm(), 0.0);

  // An arbitrary state at t = 0.3: component 0 outside the boundary layer,
  // component 1 inside.
  const double t = 0.3;
  c->SetTime(t);
  const Vector x = (Vector(4) << 30.01, -8.0004, 3.0, -2.0).finished();
  c->get_mutable_continuous_state() = x;
  const Vector dx = test::Derivatives(o, *c);
  const double l1 = 40.0 * std::exp(-2.0 * t) + 100.0;
  const double d_ainv = 1.0 / 0.0098 - 1.0 / 0.012, d_k = 1.42 / 0.0098 - 100.0;
  for (int i = 0; i < 2; ++i) {
    const double err = x(i) - x1(i);
    const double sat = std::max(-1.0, std::min(1.0, err / 1e-3));
    const double l2 = l1 * (210.0 + (d_ainv * std::abs(u(i) - x1(i)) + d_k * std::abs(qdd(i))) / 0.1);
    const double g2 = l2 / l1 * 20.0;
    const double d1 = -20.0 * err - l1 * sat + x(2 + i);
    const double d2 = -g2 * err - l2 * sat + (u(i) - x1(i)) / 0.012 - 100.0 * qdd(i);
    EXPECT_NEAR(dx(i), d1, 1e-9 * std::abs(d1)) << i;
    EXPECT_NEAR(dx(2 + i), d2, 1e-9 * std::abs(d2)) << i;
    EXPECT_NEAR(o.Lambda2(t, u - x1, qdd)(i), l2, 1e-9 * l2);
  }
  // The cap c_u bounds the |u − x_1| term.
  p.c_u = 10.0;
  SlidingObserver capped(p);
  const double l2_capped = l1 * (210.0 + (d_ainv * 10.0 + d_k * 1.5) / 0.1);
  EXPECT_NEAR(capped.Lambda2(t, u - x1, qdd)(0), l2_capped, 1e-9 * l2_capped);
}

// Synthetic joint torque with known derivatives, and the true model's input:
// A τ̈_j = u − τ_j − H_m q̈ with H_m = 1, A = 0.01 (K_j = 100).
Vec2 Tau(double t) { return Vec2(20.0 + 5.0 * std::sin(2.0 * t + 0.3), 10.0 - 3.0 * std::cos(3.0 * t + 0.5)); }
Vec2 TauDot(double t) { return Vec2(10.0 * std::cos(2.0 * t + 0.3), 9.0 * std::sin(3.0 * t + 0.5)); }
Vec2 TauDdot(double t) { return Vec2(-20.0 * std::sin(2.0 * t + 0.3), 27.0 * std::cos(3.0 * t + 0.5)); }
Vec2 Qdd(double t) { return Vec2(-2.7 * std::sin(3.0 * t), 0.8 * std::sin(2.0 * t)); }
constexpr double kHm = 1.0, kA = 0.01;

struct ObserverRun {
  double x1_err_max{0}, x2_err_max{0}, x2_err0{0}, d_over_bound_max{0};
};

ObserverRun RunObserver(const SlidingObserverParams& p, double t_conv, double t_final) {
  DiagramBuilder b("observer_test");
  using WF = TimeFunctionSource::WritingFunction;
  auto* tau = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = Tau(t); }), "tau_j");
  auto* u = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) {
    y = Tau(t) + kHm * Qdd(t) + kA * TauDdot(t);
  }), "u");
  auto* qdd = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = Qdd(t); }), "qdd");
  auto* obs = b.AddSystem<SlidingObserver>(p, "observer");
  b.Connect(tau->get_output_port(), obs->get_input_port("tau_j"));
  b.Connect(u->get_output_port(), obs->get_input_port("u"));
  b.Connect(qdd->get_output_port(), obs->get_input_port("qdd"));
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-8;
  config.atol = 1e-10;
  config.max_step = 1e-3;
  Simulator sim(*d, config);
  ObserverRun r;
  sim.set_monitor([&](const Context& root) {
    const double t = root.time();
    const Context& oc = root.GetSubsystemContext(*obs);
    const ConstVectorMap x = oc.continuous_state();
    const Vec2 x1_err = x.head(2) - Tau(t);
    const Vec2 x2_err = x.tail(2) - TauDot(t);
    // The model error the observer must absorb, against its assumed bound.
    const Vec2 a_hat_inv = p.a_hat.cwiseInverse();
    const Vec2 u_x1 = kHm * Qdd(t) + kA * TauDdot(t);
    for (int i = 0; i < 2; ++i) {
      const double d_unc = (a_hat_inv(i) - 1.0 / kA) * u_x1(i) -
                           (a_hat_inv(i) * p.h_m_hat(i) - kHm / kA) * Qdd(t)(i);
      const double bound = obs->bounds().d_ainv(i) * std::abs(u_x1(i)) + obs->bounds().d_k(i) * std::abs(Qdd(t)(i));
      if (bound > 0) r.d_over_bound_max = std::max(r.d_over_bound_max, std::abs(d_unc) / bound);
    }
    if (t >= t_conv) {
      r.x1_err_max = std::max(r.x1_err_max, x1_err.cwiseAbs().maxCoeff());
      r.x2_err_max = std::max(r.x2_err_max, x2_err.cwiseAbs().maxCoeff());
    }
    return MonitorStatus::Continue();
  });
  sim.Initialize();
  const ConstVectorMap x0 = sim.get_context().GetSubsystemContext(*obs).continuous_state();
  EXPECT_EQ((x0.head(2) - Tau(0.0)).norm(), 0.0);  // x̂_1(0) = τ_j(0)
  r.x2_err0 = (x0.tail(2) - TauDot(0.0)).cwiseAbs().maxCoeff();
  const SimulationResult res = sim.AdvanceTo(t_final);
  EXPECT_FALSE(res.stopped_early) << res.stop_reason;
  return r;
}

// x̃_2 converges at the rate Λ_1⁻¹Λ_2 ≥ φ Δ = 210 /s; after 0.2 s the initial
// error 10 N m/s has decayed by e^(−42). In steady state x̃_2 ≈ d / (φ (Δ + b/δ))
// with |d| ≤ b (b the assumed bound), so |x̃_2| < δ.
TEST(SlidingObserver, ConvergesWithExactModel) {
  SlidingObserverParams p;
  p.h_m_hat = Vec2(1.0, 1.0);
  p.a_hat = Vec2(0.01, 0.01);
  const ObserverRun r = RunObserver(p, 0.2, 3.0);
  EXPECT_NEAR(r.x2_err0, 10.0 * std::cos(0.3), 1e-12);  // x̂_2(0) = 0 while τ̇_j(0) ≠ 0
  // No model error: x̃_1 and x̃_2 are integration error only (measured in
  // docs/model.md §7), far inside the boundary layer ε_o = 1e-3 and far
  // below δ = 0.1.
  EXPECT_LT(r.x1_err_max, 1e-10);
  EXPECT_LT(r.x2_err_max, 1e-6);
}

TEST(SlidingObserver, ConvergesBelowDeltaWithSpecModelError) {
  SlidingObserverParams p;  // Ĥ_m = 1.2, Â = 0.012 against H_m = 1, A = 0.01
  const ObserverRun r = RunObserver(p, 0.2, 3.0);
  EXPECT_LE(r.d_over_bound_max, 1.0);  // the default bounds hold for this plant
  EXPECT_GT(r.d_over_bound_max, 0.2);  // and the model error is substantial
  EXPECT_LT(r.x1_err_max, p.eps_o);
  EXPECT_LT(r.x2_err_max, p.delta) << "max |x̂_2 − τ̇_j| = " << r.x2_err_max;
}


using test::CountEvaluationAllocations;

TEST(SlidingObserver, EvaluationDoesNotAllocate) {
  SlidingObserver o;
  auto c = o.CreateDefaultContext();
  c->FixInputPortValue(o.tau_j_port(), Vec2(3.0, 4.0));
  c->FixInputPortValue(o.u_port(), Vec2(5.0, 1.0));
  c->FixInputPortValue(o.qdd_port(), Vec2(0.5, -0.5));
  c->SetTime(0.4);
  EXPECT_EQ(CountEvaluationAllocations(o, *c), 0);
}

}  // namespace
}  // namespace blockwork::robot
