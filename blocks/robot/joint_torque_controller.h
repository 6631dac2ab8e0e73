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

/// Model estimates, uncertainty bounds and gains of JointTorqueController
/// (docs/model.md §6); every Vec2 is a diagonal, every entry finite.
struct JointTorqueControllerParams {
  Vec2 h_m_hat{1.2, 1.2};     ///< Ĥ_m, motor inertia estimate [kg m²], > 0.
  Vec2 a_hat{0.012, 0.012};   ///< Â = Ĥ_m K̂_j⁻¹ [s²], > 0.
  Vec2 d_h{0.22, 0.22};       ///< D_H ≥ |Ĥ_m − H_m| [kg m²], ≥ 0.
  Vec2 d_a{2.2e-3, 2.2e-3};   ///< D_A ≥ |Â − A| [s²], ≥ 0.
  Vec2 p_j{250.0, 250.0};     ///< P_J, linear gain on s [s], ≥ 0.
  Vec2 lambda_j{200.0, 200.0};  ///< Λ_J, slope of s = ė_τ + Λ_J e_τ [1/s], > 0.
  Vec2 n_j{200.0, 200.0};     ///< N_J, margin of G_J over the uncertainty it bounds [N m], ≥ 0.
  Vec2 t_m{10.0, 10.0};       ///< T_m [N m], ≥ 0 (a constant of G_J, not a saturation).
  double phi_j{1.0};          ///< Boundary layer φ_J of sat(s/φ_J) [N m/s], ≥ 0; 0: exact sign.
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

/// Sliding-mode controller of the motor + spring subsystem that makes the
/// joint torque τ_j track τ_md (docs/model.md §6).
class JointTorqueController final : public LeafSystem {
 public:
  /// Declares the six inputs and outputs u and s (no state); throws
  /// blockwork::Error naming the block if `params` fail Validate or `name`
  /// is not a valid system name.
  explicit JointTorqueController(JointTorqueControllerParams params = {},
                                 std::string name = "joint_torque_controller");

  /// The parameters the block was built with.
  const JointTorqueControllerParams& params() const { return params_; }
  /// Input tau_j (2): the measured joint torque τ_j [N m].
  InputPortIndex tau_j_port() const { return tau_j_; }
  /// Input tau_j_dot (2): τ̇_j, the observer's x̂_2 [N m/s].
  InputPortIndex tau_j_dot_port() const { return tau_j_dot_; }
  /// Input tau_md (2): the desired joint torque τ_md [N m].
  InputPortIndex tau_md_port() const { return tau_md_; }
  /// Input tau_md_dot (2): τ̇_md [N m/s].
  InputPortIndex tau_md_dot_port() const { return tau_md_dot_; }
  /// Input tau_md_ddot (2): τ̈_md [N m/s²].
  InputPortIndex tau_md_ddot_port() const { return tau_md_ddot_; }
  /// Input qdd (2): the link acceleration q̈ [rad/s²].
  InputPortIndex qdd_port() const { return qdd_; }
  /// Output u (2): the motor torque of eq. 30 [N m], not saturated; reads every input.
  OutputPortIndex u_port() const { return u_out_; }
  /// Output s (2): the sliding variable ė_τ + Λ_J e_τ [N m/s]; reads tau_j,
  /// tau_j_dot, tau_md and tau_md_dot.
  OutputPortIndex s_port() const { return s_out_; }

 private:
  void CalcU(const Context& context, VectorRef out) const;
  void CalcS(const Context& context, VectorRef out) const;

  JointTorqueControllerParams params_;
  InputPortIndex tau_j_, tau_j_dot_, tau_md_, tau_md_dot_, tau_md_ddot_, qdd_;
  OutputPortIndex u_out_, s_out_;
};

}  // namespace blockwork::robot
