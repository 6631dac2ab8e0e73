// Tests of RigidSubsystemController (docs/model.md §5, paper eqs. 8–13).
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/simulator.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"
#include "support/evaluation_allocations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Fixes all seven inputs of a controller's own context.
void FixInputs(const RigidSubsystemController& ctrl, Context& c, const Vec2& q, const Vec2& qd,
               const Vec2& xd, const Vec2& xd_d, const Vec2& xdd_d, const Vec2& f_n,
               const Vec2& ft_hat) {
  c.FixInputPortValue(ctrl.q_port(), q);
  c.FixInputPortValue(ctrl.qd_port(), qd);
  c.FixInputPortValue(ctrl.x_d_port(), xd);
  c.FixInputPortValue(ctrl.xd_d_port(), xd_d);
  c.FixInputPortValue(ctrl.xdd_d_port(), xdd_d);
  c.FixInputPortValue(ctrl.f_n_port(), f_n);
  c.FixInputPortValue(ctrl.ft_hat_port(), ft_hat);
}

TEST(RigidSubsystemController, ValidatesParameters) {
  auto error = [](const RigidSubsystemControllerParams& p) {
    return test::ErrorOf([&] { RigidSubsystemController c(p, "rc"); });
  };
  const std::string rc = "RigidSubsystemController 'rc': parameter ";
  RigidSubsystemControllerParams p;
  p.lambda_r = Vec2(250.0, 0.0);
  EXPECT_EQ(error(p), rc + "'lambda_r' is [250, 0]; expected every entry finite and > 0 (entry 1 is not)");
  p = {};
  p.gamma_r(2) = -1.0;
  EXPECT_EQ(error(p),
            rc + "'gamma_r' is [0.1, 0.1, -1, 0.1, 0.1]; expected every entry finite and >= 0 (entry 2 is not)");
  p = {};
  p.sigma = Vec2(1.0, 0.5);
  EXPECT_EQ(error(p), rc + "'sigma' is [1, 0.5]; expected every entry 0 or 1 (entry 1 is not)");
  p = {};
  p.k_s = 0.0;
  EXPECT_EQ(error(p), rc + "'k_s' is 0; expected a finite value > 0");
  p = {};
  p.p_hat0 = Vector::Ones(3);
  EXPECT_EQ(error(p), rc + "'p_hat0' is of size 3; expected size 5 or empty");
  p.p_hat0 = Vector::Ones(5);
  p.p_hat0(4) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error(p), rc + "'p_hat0' is [1, 1, 1, 1, inf]; expected every entry finite (entry 4 is not)");
  p.p_hat0(4) = 1.0;
  p.p_hat0_scale = std::numeric_limits<double>::quiet_NaN();  // unused when p_hat0 is given
  EXPECT_EQ(error(p), "(no error)");
  p.p_hat0.resize(0);
  EXPECT_EQ(error(p), rc + "'p_hat0_scale' is nan; expected a finite value");
  p = {};
  p.geometry.m2 = 0.0;
  EXPECT_EQ(error(p), rc + "'m2' is 0; expected a finite value > 0");
  p = {};
  p.gamma_r.setZero();  // the no_adaptation ablation is a valid setting
  p.r.setZero();
  p.sigma = Vec2(0.0, 1.0);
  EXPECT_EQ(error(p), "(no error)");
}

TEST(RigidSubsystemController, PortsStateAndFeedthrough) {
  RigidSubsystemController ctrl;
  EXPECT_EQ(ctrl.num_input_ports(), 7);
  EXPECT_EQ(ctrl.num_continuous_states(), 5);
  const OutputPort& tau = ctrl.get_output_port("tau_md");
  for (int i = 0; i < ctrl.num_input_ports(); ++i) {
    EXPECT_TRUE(tau.HasDirectFeedthrough(InputPortIndex(i))) << ctrl.get_input_port(InputPortIndex(i)).name();
  }
  for (const char* out : {"s_r_prime", "s_r"}) {
    const OutputPort& s = ctrl.get_output_port(out);
    EXPECT_TRUE(s.HasDirectFeedthrough(ctrl.q_port()));
    EXPECT_TRUE(s.HasDirectFeedthrough(ctrl.qd_port()));
    EXPECT_TRUE(s.HasDirectFeedthrough(ctrl.x_d_port()));
    EXPECT_TRUE(s.HasDirectFeedthrough(ctrl.xd_d_port()));
    EXPECT_FALSE(s.HasDirectFeedthrough(ctrl.xdd_d_port()));
    EXPECT_FALSE(s.HasDirectFeedthrough(ctrl.f_n_port()));
    EXPECT_FALSE(s.HasDirectFeedthrough(ctrl.ft_hat_port()));
  }
  // p̂(0) = 0.8 p (docs/model.md §5).
  auto c = ctrl.CreateDefaultContext();
  const Vec5 p = LinkParameters(ArmGeometry{});
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(c->continuous_state()(i), 0.8 * p(i));
  EXPECT_NEAR(p(3), 178.26732, 1e-9);

  // p_hat shows the state itself: no inputs, nothing computed, a new state seen at once.
  const OutputPort& p_hat = ctrl.get_output_port("p_hat");
  EXPECT_EQ(p_hat.index(), ctrl.p_hat_port());
  EXPECT_EQ(p_hat.size(), 5);
  EXPECT_TRUE(internal::PortAccess::is_state_view(p_hat));
  EXPECT_TRUE(p_hat.feedthrough().empty());
  const Vec5 state(1.5, -2.0, 0.25, 150.0, 40.0);
  c->get_mutable_continuous_state() = state;
  const Vector shown = p_hat.Eval(*c);  // no input is fixed: a view needs none
  ASSERT_EQ(shown.size(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(shown(i), state(i));
}

// A smooth joint trajectory and desired task trajectory, to test the
// controller's algebra at an arbitrary operating point.
struct Sample {
  Vec2 q, qd, xd, xd_d, xdd_d;
};
Sample At(double t) {
  Sample s;
  s.q = Vec2(-1.4 + 0.3 * t + 0.2 * t * t, 1.5 - 0.4 * t + 0.1 * t * t);
  s.qd = Vec2(0.3 + 0.4 * t, -0.4 + 0.2 * t);
  s.xd = Vec2(0.42 + 0.03 * std::sin(2.0 * t), -0.38 + 0.02 * std::cos(3.0 * t));
  s.xd_d = Vec2(0.06 * std::cos(2.0 * t), -0.06 * std::sin(3.0 * t));
  s.xdd_d = Vec2(-0.12 * std::sin(2.0 * t), -0.18 * std::cos(3.0 * t));
  return s;
}

TEST(RigidSubsystemController, TorqueLawMatchesModelWithFiniteDifferenceReference) {
  RigidSubsystemControllerParams params;
  params.p_hat0_scale = 1.0;  // p̂ = p: Y p̂ must equal M q̈_r + C q̇_r + G
  RigidSubsystemController ctrl(params);
  const ArmGeometry g;
  auto c = ctrl.CreateDefaultContext();
  const Vec2 f_n(0.0, -1.5), ft_hat(0.3, 0.0);

  // q̇_r(t) along the trajectory, to get q̈_r by central differences (this
  // checks the J̇ term of q̈_r = J⁻¹ (v̇_r − J̇ q̇_r) independently).
  auto qd_r_at = [&](double t) {
    const Sample s = At(t);
    FixInputs(ctrl, *c, s.q, s.qd, s.xd, s.xd_d, s.xdd_d, f_n, ft_hat);
    return ctrl.CalcReferenceJointVelocity(*c);
  };
  const double t = 0.37, h = 1e-5;
  const Vec2 qdd_r_fd = (qd_r_at(t + h) - qd_r_at(t - h)) / (2.0 * h);
  const Vec2 qd_r = qd_r_at(t);
  const Sample s = At(t);
  // The sample's q̇ is dq/dt, so the trajectory is consistent.
  const Mat2 J = Jacobian(g, s.q);
  const Vec2 e = ForwardKinematics(g, s.q) - s.xd;
  const Vec2 ed = J * s.qd - s.xd_d;
  const Vec2 s_prime = ed + params.lambda_r.cwiseProduct(e);
  const Vec2 expected = MassMatrix(g, s.q) * qdd_r_fd + CoriolisMatrix(g, s.q, s.qd) * qd_r +
                        Gravity(g, s.q) +
                        J.transpose() * (-params.r.cwiseProduct(s_prime) + f_n + ft_hat);
  const Vector tau = ctrl.get_output_port(ctrl.tau_md_port()).Eval(*c);
  // Central difference error ~ h² |q⃛_r| ~ 1e-9; relative tolerance 1e-7.
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(tau(i), expected(i), 1e-7 * expected.norm()) << i;

  const Vector sp = ctrl.get_output_port(ctrl.s_r_prime_port()).Eval(*c);
  EXPECT_NEAR(sp(0), s_prime(0), 1e-12);
  EXPECT_NEAR(sp(1), s_prime(1), 1e-12);
  // Hybrid s_r = (Σ + T K_s) s'_r = [s'_x, 100 s'_y].
  const Vector sh = ctrl.get_output_port(ctrl.s_r_port()).Eval(*c);
  EXPECT_NEAR(sh(0), s_prime(0), 1e-12);
  EXPECT_NEAR(sh(1), 100.0 * s_prime(1), 1e-10);
}

TEST(RigidSubsystemController, AdaptiveLawIsMinusGammaYTransposeVelocityError) {
  RigidSubsystemControllerParams params;
  params.gamma_r << 0.1, 0.2, 0.3, 0.05, 0.07;
  RigidSubsystemController ctrl(params);
  const ArmGeometry g;
  auto c = ctrl.CreateDefaultContext();
  const Sample s = At(0.81);
  FixInputs(ctrl, *c, s.q, s.qd, s.xd, s.xd_d, s.xdd_d, Vec2(0.0, -2.0), Vec2(0.2, 0.0));
  const Vector dp = test::Derivatives(ctrl, *c);

  // Reference velocities recomputed here from the definitions.
  const Mat2 J = Jacobian(g, s.q);
  const Vec2 e = ForwardKinematics(g, s.q) - s.xd;
  const Vec2 ed = J * s.qd - s.xd_d;
  const Vec2 v_r = s.xd_d - params.lambda_r.cwiseProduct(e);
  const Vec2 vd_r = s.xdd_d - params.lambda_r.cwiseProduct(ed);
  const Vec2 qd_r = J.inverse() * v_r;
  const Vec2 qdd_r = J.inverse() * (vd_r - JacobianDot(g, s.q, s.qd) * qd_r);
  const Mat25 Y = Regressor(ArmTrig(s.q), s.qd, qd_r, qdd_r);
  const Vec5 expected_joint = -params.gamma_r.cwiseProduct(Y.transpose() * (s.qd - qd_r));
  // The paper's form, through the s'_r output: −Γ Yᵀ J⁻¹ s'_r.
  const Vec2 sp = ctrl.get_output_port(ctrl.s_r_prime_port()).Eval(*c);
  const Vec5 expected_task = -params.gamma_r.cwiseProduct(Y.transpose() * (J.inverse() * sp));
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(dp(i), expected_joint(i), 1e-10 * (1.0 + expected_joint.norm())) << i;
    EXPECT_NEAR(dp(i), expected_task(i), 1e-9 * (1.0 + expected_task.norm())) << i;
  }
  EXPECT_GT(expected_joint.norm(), 1e-3);  // the check is not vacuous

  // Γ_r = 0: no adaptation.
  params.gamma_r.setZero();
  RigidSubsystemController frozen(params);
  auto cf = frozen.CreateDefaultContext();
  FixInputs(frozen, *cf, s.q, s.qd, s.xd, s.xd_d, s.xdd_d, Vec2::Zero(), Vec2::Zero());
  EXPECT_EQ(test::Derivatives(frozen, *cf).norm(), 0.0);
}

// Test-local rigid arm driven by ideal torque: M q̈ + C q̇ + G = τ (no contact).
class IdealTorqueArm final : public LeafSystem {
 public:
  explicit IdealTorqueArm(const Vec2& q0) : LeafSystem("arm") {
    tau_ = DeclareInputPort("tau", 2);
    DeclareVectorOutputPort("q", 2, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y = c.continuous_state().head(2); });
    DeclareVectorOutputPort("qd", 2, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y = c.continuous_state().tail(2); });
    Vector x0(4);
    x0 << q0(0), q0(1), 0.0, 0.0;  // (element-wise: GCC 12 warns falsely on a Vec2 segment copy)
    DeclareContinuousState(x0);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef d) const override {
    const Vec2 q = c.continuous_state().head(2);
    const Vec2 qd = c.continuous_state().tail(2);
    const Vec2 tau = c.input(tau_);
    d.head(2) = qd;
    d.tail(2) = MassMatrix(g_, q).ldlt().solve(tau - CoriolisMatrix(g_, q, qd) * qd - Gravity(g_, q));
  }
  ArmGeometry g_;
  InputPortIndex tau_;
};

Vec2 DesiredX(double t) {
  return Vec2(0.40 + 0.05 * (1.0 - std::cos(2.0 * kPi * t / 1.5)), -0.40 + 0.01 * std::sin(kPi * t));
}

struct LoopResult {
  double v0{0}, v_end{0}, max_increase{0};
  double s0{0}, s_end{0}, e_end{0}, max_hr_eig{0};
  double dissipated{0};  // ∫ s'ᵀ R s' dt (trapezoid over the steps)
  Vec5 p_hat_end;
};

// Ideal-torque loop: reference → controller → arm, F_n = F̂_t = 0. Records
// V = ½ σᵀ M σ + ½ p̃ᵀ Γ⁻¹ p̃ (σ = q̇ − q̇_r = J⁻¹ s'_r) along the run.
LoopResult RunIdealTorqueLoop(const RigidSubsystemControllerParams& params, double t_final) {
  const ArmGeometry g;
  DiagramBuilder b("ideal_torque");
  const Vec2 q0 = InverseKinematicsElbowUp(g, DesiredX(0.0) + Vec2(0.01, -0.01));  // 1.4 cm off
  auto* arm = b.AddSystem<IdealTorqueArm>(q0);
  auto* ctrl = b.AddSystem<RigidSubsystemController>(params, "ctrl");
  auto* xd = b.AddSystem<TimeFunctionSource>(
      2, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y = DesiredX(t); }), "xd");
  auto* xd_d = b.AddSystem<TimeFunctionSource>(
      2, TimeFunctionSource::WritingFunction([](double t, VectorRef y) {
        y = Vec2(0.05 * (2.0 * kPi / 1.5) * std::sin(2.0 * kPi * t / 1.5),
                 0.01 * kPi * std::cos(kPi * t));
      }),
      "xd_d");
  auto* xdd_d = b.AddSystem<TimeFunctionSource>(
      2, TimeFunctionSource::WritingFunction([](double t, VectorRef y) {
        const double w = 2.0 * kPi / 1.5;
        y = Vec2(0.05 * w * w * std::cos(w * t), -0.01 * kPi * kPi * std::sin(kPi * t));
      }),
      "xdd_d");
  auto* zero_fn = b.AddSystem<Constant>(Vector(Vector::Zero(2)), "F_n");
  auto* zero_ft = b.AddSystem<Constant>(Vector(Vector::Zero(2)), "Ft_hat");
  b.Connect(arm->get_output_port("q"), ctrl->get_input_port("q"));
  b.Connect(arm->get_output_port("qd"), ctrl->get_input_port("qd"));
  b.Connect(xd->get_output_port(), ctrl->get_input_port("x_d"));
  b.Connect(xd_d->get_output_port(), ctrl->get_input_port("xd_d"));
  b.Connect(xdd_d->get_output_port(), ctrl->get_input_port("xdd_d"));
  b.Connect(zero_fn->get_output_port(), ctrl->get_input_port("F_n"));
  b.Connect(zero_ft->get_output_port(), ctrl->get_input_port("Ft_hat"));
  b.Connect(ctrl->get_output_port("tau_md"), arm->get_input_port("tau"));
  auto diagram = b.Build();

  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  config.max_step = 2e-3;  // for the trapezoid integral of the dissipation
  Simulator sim(*diagram, config);
  const Vec5 p = LinkParameters(g);
  LoopResult r;
  bool first = true;
  double v_prev = 0.0, t_prev = 0.0, power_prev = 0.0;
  auto measure = [&](const Context& root) {
    const Context& cc = root.GetSubsystemContext(*ctrl);
    const Vec2 q = cc.input(ctrl->q_port());
    const Vec2 sp = ctrl->get_output_port(ctrl->s_r_prime_port()).Eval(cc);
    const Vec2 sigma = Jacobian(g, q).inverse() * sp;
    const Vec5 p_err = Vec5(cc.continuous_state()) - p;
    double v = 0.5 * sigma.dot(MassMatrix(g, q) * sigma);
    for (int i = 0; i < 5; ++i) {
      if (params.gamma_r(i) > 0.0) v += 0.5 * p_err(i) * p_err(i) / params.gamma_r(i);
    }
    const Mat2 J_inv = Jacobian(g, q).inverse();
    const Mat2 h_r = J_inv.transpose() * MassMatrix(g, q) * J_inv;
    // Largest eigenvalue of the symmetric 2x2 H_r, in closed form.
    const double mean = 0.5 * (h_r(0, 0) + h_r(1, 1)), half_diff = 0.5 * (h_r(0, 0) - h_r(1, 1));
    r.max_hr_eig = std::max(r.max_hr_eig, mean + std::hypot(half_diff, 0.5 * (h_r(0, 1) + h_r(1, 0))));
    const double power = sp.dot(params.r.cwiseProduct(sp));
    if (first) {
      r.v0 = v;
      r.s0 = sp.norm();
      first = false;
    } else {
      r.max_increase = std::max(r.max_increase, v - v_prev);
      r.dissipated += 0.5 * (power + power_prev) * (root.time() - t_prev);
    }
    v_prev = v;
    t_prev = root.time();
    power_prev = power;
    r.v_end = v;
    r.s_end = sp.norm();
    r.e_end = (ForwardKinematics(g, q) - DesiredX(root.time())).norm();
    r.p_hat_end = cc.continuous_state();
    return MonitorStatus::Continue();
  };
  sim.set_monitor(measure);
  sim.Initialize();
  measure(sim.get_context());
  const SimulationResult res = sim.AdvanceTo(t_final);
  EXPECT_FALSE(res.stopped_early) << res.stop_reason;
  return r;
}

TEST(RigidSubsystemController, IdealTorqueExactParametersSlidingErrorDecays) {
  RigidSubsystemControllerParams params;
  params.p_hat0_scale = 1.0;
  params.gamma_r.setZero();  // p̂ = p stays exact
  const double t_final = 10.0;
  const LoopResult r = RunIdealTorqueLoop(params, t_final);
  // Closed loop: H_r ṡ' = −(C_r + R) s'. With V = ½ s'ᵀ H_r s', V̇ = −s'ᵀ R s'
  // ≤ −2 (R_min / λ_max(H_r)) V, so V(T) ≤ V(0) exp(−2 R T / max λ_max(H_r)).
  ASSERT_GT(r.v0, 1e-3);
  EXPECT_LE(r.max_increase, 1e-9 * r.v0);  // V never increases (integration noise only)
  const double bound = r.v0 * std::exp(-2.0 * 50.0 * t_final / r.max_hr_eig);
  EXPECT_LE(r.v_end, bound * 1.01) << "v0 " << r.v0 << " max eig " << r.max_hr_eig;
  EXPECT_NEAR(r.v0 - r.v_end, r.dissipated, 1e-4 * r.v0);  // V(0) − V(T) = ∫ s'ᵀ R s' dt
  EXPECT_LT(r.s_end, 1e-3 * r.s0);
  // ė = −Λ_r e + s'_r: the tracking error follows s' down, |e| ≲ |s'|/Λ_r.
  EXPECT_LT(r.e_end, 2.0 * r.s_end / 250.0 + 1e-9);
}

TEST(RigidSubsystemController, IdealTorqueAdaptiveLyapunovDecreasesAndSlidingErrorFalls) {
  RigidSubsystemControllerParams params;  // p̂(0) = 0.8 p, Γ_r = 0.1 I
  const double t_final = 4.0;
  const LoopResult r = RunIdealTorqueLoop(params, t_final);
  // V = ½σᵀMσ + ½p̃ᵀΓ⁻¹p̃ is non-increasing (V̇ = −s'ᵀRs'): a wrong sign in
  // the adaptive law or in the torque law would make it grow.
  ASSERT_GT(r.v0, 1.0);
  EXPECT_LE(r.max_increase, 1e-8 * r.v0);
  EXPECT_NEAR(r.v0 - r.v_end, r.dissipated, 1e-4 * r.v0);  // V(0) − V(T) = ∫ s'ᵀ R s' dt
  EXPECT_LT(r.v_end, r.v0);
  // With the default Γ_r = 0.1 adaptation is slow (V(0) is almost all
  // ½ p̃ᵀΓ⁻¹p̃, dissipated at s'ᵀRs' over minutes), so after 4 s a residual
  // s' sustained by the parameter error stays, and |e| ≈ |s'|/Λ_r (measured
  // in docs/model.md §5, "Finding"). Regression bounds with ~25 % margin:
  EXPECT_LT(r.s_end, 0.22 * r.s0) << r.s_end << " vs " << r.s0;
  EXPECT_LT(r.e_end, 3e-3);
}


using test::CountEvaluationAllocations;

TEST(RigidSubsystemController, EvaluationDoesNotAllocate) {
  RigidSubsystemController ctrl;
  auto c = ctrl.CreateDefaultContext();
  const Sample s = At(0.5);
  FixInputs(ctrl, *c, s.q, s.qd, s.xd, s.xd_d, s.xdd_d, Vec2(0.0, -1.0), Vec2(0.1, 0.0));
  EXPECT_EQ(CountEvaluationAllocations(ctrl, *c), 0);
}

}  // namespace
}  // namespace blockwork::robot
