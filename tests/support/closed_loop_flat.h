// The paper's 25-state closed loop (docs/model.md §1–§8) written as
// one flat C++ function: the baseline that the diagram
// (diagrams/paper_closed_loop.h, nominal variant, torque noise 0) is
// measured against. Benchmarks and tests only.
//
// It evaluates the blocks' equations in the blocks' own order with the same
// math kernels (blocks/robot/arm_model.h, EvaluateHybridReference,
// FrictionCoefficient, DeriveObserverBounds, and blocks/robot/switching.h's
// Sign, Saturate, SignFunction), so it agrees
// with the diagram's derivatives to rounding. The state offsets are read
// from the diagram once, so the flat function takes the diagram's state
// vector as is.
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/blocks/robot/hybrid_reference.h>
#include <blockwork/blocks/robot/joint_torque_controller.h>
#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/blocks/robot/switching.h>
#include <blockwork/diagrams/paper_closed_loop.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace blockwork::test {

class FlatClosedLoop {
 public:
  using Vec2 = robot::Vec2;
  using Vec5 = robot::Vec5;
  using Mat2 = robot::Mat2;
  using Mat25 = robot::Mat25;

  /// Parameters from the loop's effective options; state offsets from its diagram.
  explicit FlatClosedLoop(const diagrams::ClosedLoop& loop) : o_(loop.options) {
    const Diagram& d = *loop.diagram;
    auto offset = [&](const System* leaf, const char* what) {
      if (leaf == nullptr) throw Error(std::string("FlatClosedLoop: the loop has no ") + what);
      return d.continuous_state_offset(*leaf);
    };
    arm_ = offset(loop.arm, "arm");
    rigid_ = offset(loop.rigid, "rigid controller");
    observer_ = offset(loop.observer, "observer");
    mrac_ = offset(loop.mrac, "friction MRAC");
    filter_ = offset(&loop.controller->GetSubsystemByName("tau_md_filter"), "tau_md filter");
    if (d.num_continuous_states() != 25) throw Error("FlatClosedLoop: expected 25 states");
    bounds_ = robot::DeriveObserverBounds(o_.observer.h_m_hat, o_.observer.a_hat, o_.observer.d_h, o_.observer.d_a);
    a_hat_inv_ = o_.observer.a_hat.cwiseInverse();
    k_j_hat_ = a_hat_inv_.cwiseProduct(o_.observer.h_m_hat);
  }

  /// xdot = f(t, x), both of size 25 in the diagram's state order.
  void Derivatives(double t, const double* x, double* xdot) const {
    using namespace robot;
    const ArmGeometry& g = o_.arm.geometry;
    // ---- plant: arm outputs, contact, friction (§1–§3) --------------------
    const Vec2 q(x[arm_ + 0], x[arm_ + 1]), qd(x[arm_ + 2], x[arm_ + 3]);
    const Vec2 th(x[arm_ + 4], x[arm_ + 5]), thd(x[arm_ + 6], x[arm_ + 7]);
    const Vec2 tau_j = o_.arm.Kj.cwiseProduct(th - q);
    const ArmTrig trig(q);  // once for the plant's six kernels
    const Mat2 J = Jacobian(g, trig);
    const Vec2 X = ForwardKinematics(g, trig);
    const Vec2 Xd = J * qd;
    const double delta = o_.contact.y_s - X(1);
    const Vec2 F_n(0.0, delta > 0.0 ? -o_.contact.K_s * delta : 0.0);
    const double nu = Xd(0);
    const double w_n = std::abs(F_n(1));
    const Vec2 F_t(FrictionCoefficient(o_.friction, std::abs(nu)) * w_n *
                       SignFunction(o_.friction.sign_mode, nu, o_.friction.eps_v),
                   0.0);
    const Vec2 F_s = F_n + F_t;
    const Vec2 rhs_free = tau_j - CoriolisMatrix(g, trig, qd) * qd - Gravity(g, trig);
    const Vec2 qdd = MassMatrix(g, trig).inverse() * (rhs_free - J.transpose() * F_s);
    const Vec2 Xdd = J * qdd + JacobianDot(g, trig, qd) * qd;
    const Vec2 tau_j_meas = tau_j + Vec2::Zero();  // torque sensor, noise 0

    // ---- controller: reference, MRAC output, rigid controller (§4, §5, §8) --
    const HybridReferenceValue ref = EvaluateHybridReference(o_.reference, t);
    const double mu_hat = x[mrac_ + 0];
    const double w_s = std::abs(F_s(1));
    const double sgn = SignFunction(o_.mrac.sign_mode, nu, o_.mrac.eps_v);
    const Vec2 Ft_hat(mu_hat * w_s * sgn, 0.0);

    const RigidSubsystemControllerParams& rp = o_.rigid;
    const ArmGeometry& gr = rp.geometry;
    // The controller works on the measured q (here the same numbers) with its
    // own model, as the block does: its own sines and cosines and its own J.
    const ArmTrig trig_r(q);
    const Mat2 Jr = Jacobian(gr, trig_r);
    const Vec2 e = ForwardKinematics(gr, trig_r) - ref.x;
    const Vec2 ed = Jr * qd - ref.xd;
    const Vec2 s_prime = ed + rp.lambda_r.cwiseProduct(e);
    const Mat2 J_inv = Jr.inverse();
    const Vec2 v_r = ref.xd - rp.lambda_r.cwiseProduct(e);
    const Vec2 vd_r = ref.xdd - rp.lambda_r.cwiseProduct(ed);
    const Vec2 qd_r = J_inv * v_r;
    const Vec2 qdd_r = J_inv * (vd_r - JacobianDot(gr, trig_r, qd) * qd_r);
    const Mat25 Y = Regressor(trig_r, qd, qd_r, qdd_r);
    Vec5 p_hat;
    for (int i = 0; i < 5; ++i) p_hat(i) = x[rigid_ + i];
    const Vec2 f_task = -rp.r.cwiseProduct(s_prime) + F_n + Ft_hat;
    const Vec2 tau_md = Y * p_hat + Jr.transpose() * f_task;
    const Vec5 p_hat_dot = -rp.gamma_r.cwiseProduct(Y.transpose() * (qd - qd_r));

    // ---- tau_md filter (§6) ------------------------------------------------
    const double wf = o_.tau_md_filter.omega_f;
    const Vec2 z0(x[filter_ + 0], x[filter_ + 1]), z1(x[filter_ + 2], x[filter_ + 3]);
    const Vec2 tau_md_dot = z1;
    const Vec2 tau_md_ddot = wf * wf * (tau_md - z0) - 2.0 * wf * z1;

    // ---- joint torque controller (§6) ---------------------------------------
    const JointTorqueControllerParams& jp = o_.joint_torque;
    const Vec2 x2_hat(x[observer_ + 2], x[observer_ + 3]);
    const Vec2 e_tau = tau_j_meas - tau_md;
    const Vec2 ed_tau = x2_hat - tau_md_dot;
    const Vec2 s = ed_tau + jp.lambda_j.cwiseProduct(e_tau);
    Vec2 u;
    for (int i = 0; i < 2; ++i) {
      const double g_j = jp.d_h(i) * std::abs(qdd(i)) +
                         jp.d_a(i) * (std::abs(tau_md_ddot(i)) + jp.lambda_j(i) * std::abs(ed_tau(i))) +
                         jp.t_m(i) + jp.n_j(i);
      u(i) = tau_j_meas(i) + jp.h_m_hat(i) * qdd(i) + jp.a_hat(i) * tau_md_ddot(i) -
             jp.a_hat(i) * jp.lambda_j(i) * ed_tau(i) - jp.p_j(i) * s(i) -
             g_j * Saturate(s(i), jp.phi_j);
    }

    // ---- derivatives --------------------------------------------------------
    xdot[arm_ + 0] = qd(0);
    xdot[arm_ + 1] = qd(1);
    xdot[arm_ + 2] = qdd(0);
    xdot[arm_ + 3] = qdd(1);
    xdot[arm_ + 4] = thd(0);
    xdot[arm_ + 5] = thd(1);
    const Vec2 thdd = (u - tau_j).cwiseQuotient(o_.arm.Hm);
    xdot[arm_ + 6] = thdd(0);
    xdot[arm_ + 7] = thdd(1);
    for (int i = 0; i < 5; ++i) xdot[rigid_ + i] = p_hat_dot(i);
    xdot[filter_ + 0] = z1(0);
    xdot[filter_ + 1] = z1(1);
    xdot[filter_ + 2] = tau_md_ddot(0);
    xdot[filter_ + 3] = tau_md_ddot(1);

    // Sliding observer (§7).
    const SlidingObserverParams& op = o_.observer;
    const Vec2 u_minus_x1 = u - tau_j_meas;
    const Vec2 l1 = op.lambda_0 * std::exp(-op.k1 * t) + Vec2::Constant(op.k2);
    for (int i = 0; i < 2; ++i) {
      const double du = std::min(std::abs(u_minus_x1(i)), op.c_u);
      const double l2 =
          op.phi * l1(i) * (op.delta_gain(i) + (bounds_.d_ainv(i) * du + bounds_.d_k(i) * std::abs(qdd(i))) / op.delta);
      const double x1_err = x[observer_ + i] - tau_j_meas(i);
      const double sw = Saturate(x1_err, op.eps_o);
      const double gamma_2 = l2 / l1(i) * op.gamma_1(i);
      xdot[observer_ + i] = -op.gamma_1(i) * x1_err - l1(i) * sw + x[observer_ + 2 + i];
      xdot[observer_ + 2 + i] =
          -gamma_2 * x1_err - l2 * sw + a_hat_inv_(i) * u_minus_x1(i) - k_j_hat_(i) * qdd(i);
    }

    // Friction MRAC (§8).
    const FrictionMracParams& mp = o_.mrac;
    const double s_slide = std::abs(Xd(0));
    if (!(w_s > mp.f_min && s_slide > mp.v_min)) {
      for (int i = 0; i < 4; ++i) xdot[mrac_ + i] = 0.0;
    } else {
      const double lambda_hat = x[mrac_ + 1], rho_hat = x[mrac_ + 2], k_hat = x[mrac_ + 3];
      const double s_dot = Sign(nu) * Xdd(0);  // s > v_min > 0 here, so Sign(nu) is ±1
      const double mu_m = std::abs(F_s(0)) / w_s;
      const double mu_err = mu_hat - mu_m;
      const double coupling = w_s * sgn * s_prime(0);
      const double rf = mp.rho_f;
      xdot[mrac_ + 0] = s_dot * (lambda_hat + rho_hat * s_slide - k_hat * mu_hat) -
                        (mp.eta + std::abs(k_hat * s_dot)) * mu_err - coupling;
      xdot[mrac_ + 1] = -s_dot * mu_err / rf;
      xdot[mrac_ + 2] = -s_dot * s_slide * mu_err / rf;
      xdot[mrac_ + 3] = s_dot * mu_m * mu_err / rf;
    }
  }

  int arm_offset() const { return arm_; }

 private:
  diagrams::ClosedLoopOptions o_;
  int arm_{0}, rigid_{0}, filter_{0}, observer_{0}, mrac_{0};
  robot::ObserverBounds bounds_;
  Vec2 a_hat_inv_, k_j_hat_;
};

/// The flat function as a 25-state LeafSystem, so that the same Simulator
/// runs it: the same initial state as the loop after its initialization
/// events, the same time breakpoints (the reference's t1, t2, T_f) and the
/// same witness functions (contact penetration; FrictionMRAC's guard
/// switches when it locates them), hence the same events.
class FlatClosedLoopSystem final : public LeafSystem {
 public:
  FlatClosedLoopSystem(const diagrams::ClosedLoop& loop, const Vector& initial_state)
      : LeafSystem("flat_closed_loop"), f_(loop), y_s_(loop.options.contact.y_s), geometry_(loop.options.arm.geometry) {
    DeclareContinuousState(initial_state);
    DeclareVectorOutputPort("x", 25, Feedthrough::None(), &FlatClosedLoopSystem::CalcX);
    const auto& r = loop.options.reference;
    DeclareTimeBreakpoints({r.t1, r.t2, r.T_f});
    DeclareWitnessFunction(
        "penetration", CrossingDirection::kBoth,
        [this](const Context& c) { return y_s_ - ToolPosition(c)(1); },
        [](Context&) {});
    if (loop.options.mrac.locate_guard_switches) {  // FrictionMRAC's two guard switches, in its order
      DeclareWitnessFunction(
          "adaptation_speed", CrossingDirection::kBoth,
          [this, v_min = loop.options.mrac.v_min](const Context& c) { return std::abs(ToolVelocity(c)(0)) - v_min; },
          [](Context&) {});
      DeclareWitnessFunction(
          "adaptation_load", CrossingDirection::kBoth,
          [this, f_min = loop.options.mrac.f_min, K_s = loop.options.contact.K_s](const Context& c) {
            const double delta = y_s_ - ToolPosition(c)(1);
            return std::abs(delta > 0.0 ? -K_s * delta : 0.0) - f_min;  // |F_s,y| = |f_n|
          },
          [](Context&) {});
    }
  }

 private:
  robot::Vec2 ToolPosition(const Context& c) const {
    const auto x = c.continuous_state();
    const int a = f_.arm_offset();
    return robot::ForwardKinematics(geometry_, robot::Vec2(x[a], x[a + 1]));
  }
  robot::Vec2 ToolVelocity(const Context& c) const {
    const auto x = c.continuous_state();
    const int a = f_.arm_offset();
    return robot::Jacobian(geometry_, robot::Vec2(x[a], x[a + 1])) * robot::Vec2(x[a + 2], x[a + 3]);
  }
  void CalcX(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    f_.Derivatives(c.time(), c.continuous_state().data(), xdot.data());
  }
  FlatClosedLoop f_;
  double y_s_;
  robot::ArmGeometry geometry_;
};

}  // namespace blockwork::test
