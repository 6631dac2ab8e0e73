// JointTorqueController: sliding-mode controller of the flexible (motor +
// spring) subsystem that makes the joint torque τ_j track τ_md.
// docs/model.md §6, paper eqs. (27)–(33).
//
//   e_τ = τ_j − τ_md,   ė_τ = τ̇_j − τ̇_md   (τ̇_j from the observer)
//   s   = ė_τ + Λ_J e_τ                                              (eq. 27)
//   u   = τ_j + Ĥ_m q̈ + Â τ̈_md − Â Λ_J ė_τ − P_J s − G_J sat(s/φ_J)   (eq. 30)
//   G_J,ii = D_H,ii |q̈_i| + D_A,ii (|τ̈_md,i| + Λ_J,ii |ė_τ,i|) + T_m,i + N_J,ii  (eq. 33)
//
// With A = H_m K_j⁻¹ the true torque dynamics are A τ̈_j = u − τ_j − H_m q̈,
// so A ṡ = −P_J s − G_J sat(s/φ_J) + (Ĥ_m−H_m) q̈ + (Â−A)(τ̈_md − Λ_J ė_τ),
// and G_J dominates the bracket. docs/model.md §6 adds Â τ̈_md (missing in the
// paper's eq. 30) and its bound in G_J. sat(s/φ_J) is Saturate(s, φ_J) of
// switching.h; φ_J = 0 gives the paper's sign(s).
//
// Inputs (all size 2): tau_j (measured), tau_j_dot (observer x̂_2), tau_md,
//   tau_md_dot, tau_md_ddot, qdd (link acceleration).
// Outputs: u (2, motor torque; reads every input — a static law),
//          s (2, sliding variable; reads tau_j, tau_j_dot, tau_md, tau_md_dot).
// State: none. u is not saturated (docs/model.md §6).
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

struct JointTorqueControllerParams {
  Vec2 h_m_hat{1.2, 1.2};     // Ĥ_m diagonal [kg m²]
  Vec2 a_hat{0.012, 0.012};   // Â = Ĥ_m K̂_j⁻¹ diagonal [s²]
  Vec2 d_h{0.22, 0.22};       // D_H ≥ |Ĥ_m − H_m|
  Vec2 d_a{2.2e-3, 2.2e-3};   // D_A ≥ |Â − A|
  Vec2 p_j{250.0, 250.0};     // P_J
  Vec2 lambda_j{200.0, 200.0};  // Λ_J [1/s]
  Vec2 n_j{200.0, 200.0};     // N_J
  Vec2 t_m{10.0, 10.0};       // T_m [N m] (a constant of G_J, not a saturation)
  double phi_j{1.0};          // boundary layer φ_J [N m/s]; 0: exact sign
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

class JointTorqueController final : public LeafSystem {
 public:
  explicit JointTorqueController(JointTorqueControllerParams params = {},
                                 std::string name = "joint_torque_controller");

  const JointTorqueControllerParams& params() const { return params_; }
  InputPortIndex tau_j_port() const { return tau_j_; }
  InputPortIndex tau_j_dot_port() const { return tau_j_dot_; }
  InputPortIndex tau_md_port() const { return tau_md_; }
  InputPortIndex tau_md_dot_port() const { return tau_md_dot_; }
  InputPortIndex tau_md_ddot_port() const { return tau_md_ddot_; }
  InputPortIndex qdd_port() const { return qdd_; }
  OutputPortIndex u_port() const { return u_out_; }
  OutputPortIndex s_port() const { return s_out_; }

 private:
  void CalcU(const Context& context, VectorRef out) const;
  void CalcS(const Context& context, VectorRef out) const;

  JointTorqueControllerParams params_;
  InputPortIndex tau_j_, tau_j_dot_, tau_md_, tau_md_dot_, tau_md_ddot_, qdd_;
  OutputPortIndex u_out_, s_out_;
};

}  // namespace blockwork::robot
