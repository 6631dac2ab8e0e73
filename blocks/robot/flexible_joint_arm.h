// FlexibleJointArm: 2-DOF planar arm with flexible joints, gravity and point
// masses at the link ends (docs/model.md §1; paper eq. 1, simulated in joint
// space).
//
//   M(q) q̈ + C(q,q̇) q̇ + G(q) = τ_j − Jᵀ(q) F_s
//   H_m θ̈ + τ_j = u,   τ_j = K_j (θ − q)
//   x = FK(q),  ẋ = J q̇,  ẍ = J q̈ + J̇ q̇
//
// Inputs:  u (2, motor torques), F_s (2, force the tool applies to the
//          environment; the environment pushes back with −F_s).
// Outputs: q, qd, qdd, theta, thetad, tau_j, x, xd, xdd, tau_j_dot (2 each);
//          tau_j_dot = τ̇_j = K_j (θ̇ − q̇), the rate the observer estimates.
//          Only qdd and xdd read an input (F_s); all others are functions of
//          the state. q̈ does not read u: u acts on θ̈, and q̈ sees the motors
//          only through τ_j, which is state. q, qd, theta, thetad are views
//          of the state; tau_j, x, xd, qdd, xdd views of the cache entries.
// Cache:   "kinematics" (state only, once per evaluation): x, ẋ, J, J̇q̇, M⁻¹,
//          τ_j and τ_j − C q̇ − G; "acceleration" (reads F_s): q̈ = M⁻¹(τ_j − C q̇
//          − G − Jᵀ F_s) and ẍ, shared by the ports and the derivatives.
// State:   [q (2), q̇ (2), θ (2), θ̇ (2)].
// Params:  FlexibleJointArmParams (geometry, H_m, K_j diagonals, initial state);
//          SpecInitialCondition() gives the start of docs/model.md §9.
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Parameters and initial state of FlexibleJointArm (docs/model.md §1; the
/// start of §9 is SpecInitialCondition, not these defaults).
struct FlexibleJointArmParams {
  ArmGeometry geometry;   ///< Link masses and lengths, m1, m2, l1, l2, g0 (docs/model.md §1).
  Vec2 Hm{1.0, 1.0};      ///< Diagonal of the motor inertia H_m [kg m²], finite and > 0.
  Vec2 Kj{100.0, 100.0};  ///< Diagonal of the joint stiffness K_j [N m/rad], finite and > 0.
  Vec2 q0{Vec2::Zero()};       ///< q(0), initial link angles [rad], finite.
  Vec2 qd0{Vec2::Zero()};      ///< q̇(0), initial link velocities [rad/s], finite.
  Vec2 theta0{Vec2::Zero()};   ///< θ(0), initial motor angles [rad], finite.
  Vec2 thetad0{Vec2::Zero()};  ///< θ̇(0), initial motor velocities [rad/s], finite.
  /// Throws blockwork::Error naming the block `name` and the bad parameter.
  void Validate(const std::string& name) const;
};

/// What every port and the derivatives share, computed once per evaluation.
struct ArmKinematics {
  Vec2 x{Vec2::Zero()}, xd{Vec2::Zero()};  // tool position FK(q) and velocity J q̇
  /// \var x
  /// The tool position FK(q) [m].
  /// \var xd
  /// The tool velocity J q̇ [m/s].
  Mat2 J{Mat2::Zero()};                    ///< The tool Jacobian J(q).
  Vec2 Jdot_qd{Vec2::Zero()};              ///< J̇ q̇ [m/s²].
  Mat2 M_inv{Mat2::Zero()};                ///< M(q)⁻¹.
  Vec2 tau_j{Vec2::Zero()};                ///< τ_j = K_j (θ − q) [N m].
  Vec2 rhs_free{Vec2::Zero()};             ///< τ_j − C(q, q̇) q̇ − G(q): link torques without
                                           ///< the contact force [N m].
};

/// q̈ and ẍ, which read the contact force (computed after "kinematics").
struct ArmAcceleration {
  Vec2 qdd{Vec2::Zero()};  ///< q̈ = M⁻¹ (τ_j − C q̇ − G − Jᵀ F_s) [rad/s²].
  Vec2 xdd{Vec2::Zero()};  ///< ẍ = J q̈ + J̇ q̇ [m/s²].
};

/// 2-DOF planar arm with flexible joints, gravity and point masses,
/// simulated in joint space (docs/model.md §1).
class FlexibleJointArm final : public LeafSystem {
 public:
  /// Declares inputs u, F_s, the nine outputs, the two cache entries and the
  /// state [q, q̇, θ, θ̇] started at the params' initial values; throws
  /// blockwork::Error naming the block if `params` fail Validate or `name`
  /// is not a valid system name.
  explicit FlexibleJointArm(FlexibleJointArmParams params = {}, std::string name = "arm");

  /// The start of docs/model.md §9: the tool at rest at x_tool (default
  /// (0.40, −0.40)), elbow up, q̇ = θ̇ = 0, the motors holding gravity
  /// through the springs: θ0 = q0 + K_j⁻¹ G(q0). Other fields are copied
  /// from `base`. Throws blockwork::Error if x_tool is out of reach.
  static FlexibleJointArmParams SpecInitialCondition(FlexibleJointArmParams base = {},
                                                     const Vec2& x_tool = Vec2(0.40, -0.40));

  /// The parameters the block was built with.
  const FlexibleJointArmParams& params() const { return params_; }
  /// Input u (2): the motor torques [N m].
  InputPortIndex u_port() const { return u_; }
  /// Input F_s (2): the force the tool applies to the environment [N]; the
  /// environment pushes back with −F_s.
  InputPortIndex F_s_port() const { return F_s_; }

  /// Total energy ½q̇ᵀMq̇ + ½θ̇ᵀH_mθ̇ + ½(θ−q)ᵀK_j(θ−q) + gravity potential,
  /// of the state `x` (8); for tests and diagnostics.
  double Energy(const Eigen::Ref<const Vector>& x) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;
  void CalcKinematics(const Context& c, ArmKinematics& k) const;
  void CalcAcceleration(const Context& c, ArmAcceleration& a) const;  // reads F_s and "kinematics"
  void CalcTauJDot(const Context& c, VectorRef out) const;  // K_j (θ̇ − q̇), from the state

  FlexibleJointArmParams params_;
  InputPortIndex u_;
  InputPortIndex F_s_;
  CacheIndex kinematics_, acceleration_;
};

}  // namespace blockwork::robot
