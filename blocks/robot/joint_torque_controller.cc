// Joint torque controller (docs/model.md §6). See joint_torque_controller.h.
#include <blockwork/blocks/robot/joint_torque_controller.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/robot/switching.h>

#include <cmath>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "JointTorqueController";
}  // namespace

void JointTorqueControllerParams::Validate(const std::string& who) const {
  using block_checks::CheckNonNegative;
  using block_checks::CheckPositive;
  CheckPositive(kKind, who, "h_m_hat", h_m_hat);
  CheckPositive(kKind, who, "a_hat", a_hat);
  CheckNonNegative(kKind, who, "d_h", d_h);
  CheckNonNegative(kKind, who, "d_a", d_a);
  CheckNonNegative(kKind, who, "p_j", p_j);
  CheckPositive(kKind, who, "lambda_j", lambda_j);
  CheckNonNegative(kKind, who, "n_j", n_j);
  CheckNonNegative(kKind, who, "t_m", t_m);
  CheckNonNegative(kKind, who, "phi_j", phi_j);  // 0: the exact sign
}

JointTorqueController::JointTorqueController(JointTorqueControllerParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  tau_j_ = DeclareInputPort("tau_j", 2);
  tau_j_dot_ = DeclareInputPort("tau_j_dot", 2);
  tau_md_ = DeclareInputPort("tau_md", 2);
  tau_md_dot_ = DeclareInputPort("tau_md_dot", 2);
  tau_md_ddot_ = DeclareInputPort("tau_md_ddot", 2);
  qdd_ = DeclareInputPort("qdd", 2);
  u_out_ = DeclareVectorOutputPort(
      "u", 2, Feedthrough::On({tau_j_, tau_j_dot_, tau_md_, tau_md_dot_, tau_md_ddot_, qdd_}),
      &JointTorqueController::CalcU);
  s_out_ = DeclareVectorOutputPort("s", 2, Feedthrough::On({tau_j_, tau_j_dot_, tau_md_, tau_md_dot_}),
                                   &JointTorqueController::CalcS);
}

void JointTorqueController::CalcS(const Context& c, VectorRef out) const {
  const Vec2 e = Vec2(c.input(tau_j_)) - Vec2(c.input(tau_md_));
  const Vec2 ed = Vec2(c.input(tau_j_dot_)) - Vec2(c.input(tau_md_dot_));
  out = ed + params_.lambda_j.cwiseProduct(e);
}

void JointTorqueController::CalcU(const Context& c, VectorRef out) const {
  const JointTorqueControllerParams& p = params_;
  const Vec2 tau_j = c.input(tau_j_);
  const Vec2 tau_md_ddot = c.input(tau_md_ddot_);
  const Vec2 qdd = c.input(qdd_);
  const Vec2 e = tau_j - Vec2(c.input(tau_md_));
  const Vec2 ed = Vec2(c.input(tau_j_dot_)) - Vec2(c.input(tau_md_dot_));
  const Vec2 s = ed + p.lambda_j.cwiseProduct(e);
  for (int i = 0; i < 2; ++i) {
    const double g_j = p.d_h(i) * std::abs(qdd(i)) +
                       p.d_a(i) * (std::abs(tau_md_ddot(i)) + p.lambda_j(i) * std::abs(ed(i))) +
                       p.t_m(i) + p.n_j(i);
    out(i) = tau_j(i) + p.h_m_hat(i) * qdd(i) + p.a_hat(i) * tau_md_ddot(i) -
             p.a_hat(i) * p.lambda_j(i) * ed(i) - p.p_j(i) * s(i) - g_j * Saturate(s(i), p.phi_j);
  }
}

}  // namespace blockwork::robot
