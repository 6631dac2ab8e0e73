// FlexibleJointArm: 2-DOF planar arm with flexible joints, gravity and point
// masses at the link ends (spec §1; paper eq. 1, simulated in joint space).
//
//   M(q) q̈ + C(q,q̇) q̇ + G(q) = τ_j − Jᵀ(q) F_s
//   H_m θ̈ + τ_j = u,   τ_j = K_j (θ − q)
//   x = FK(q),  ẋ = J q̇,  ẍ = J q̈ + J̇ q̇
//
// Inputs:  u (2, motor torques), F_s (2, force the tool applies to the
//          environment; the environment pushes back with −F_s).
// Outputs: q, qd, qdd, theta, thetad, tau_j, x, xd, xdd (2 each).
//          Only qdd and xdd read an input (F_s); all others are functions of
//          the state. q̈ does not read u: u acts on θ̈, and q̈ sees the motors
//          only through τ_j, which is state.
// State:   [q (2), q̇ (2), θ (2), θ̇ (2)].
// Params:  FlexibleJointArmParams (geometry, H_m, K_j diagonals, initial state);
//          SpecInitialCondition() gives the spec §9 start.
#pragma once

#include "blocks/robot/arm_model.h"
#include "framework/leaf_system.h"

#include <string>

namespace blockwork::robot {

struct FlexibleJointArmParams {
  ArmGeometry geometry;
  Vec2 Hm{1.0, 1.0};      // diagonal of the motor inertia H_m [kg m²]
  Vec2 Kj{100.0, 100.0};  // diagonal of the joint stiffness K_j [N m/rad]
  Vec2 q0{Vec2::Zero()};
  Vec2 qd0{Vec2::Zero()};
  Vec2 theta0{Vec2::Zero()};
  Vec2 thetad0{Vec2::Zero()};
  /// Throws blockwork::Error naming the block `name` and the bad parameter.
  void Validate(const std::string& name) const;
};

class FlexibleJointArm final : public LeafSystem {
 public:
  explicit FlexibleJointArm(FlexibleJointArmParams params = {}, std::string name = "arm");

  /// Spec §9: the tool at rest at x_tool (default (0.40, −0.40)), elbow up,
  /// q̇ = θ̇ = 0, the motors holding gravity through the springs:
  /// θ0 = q0 + K_j⁻¹ G(q0). Other fields are copied from `base`.
  static FlexibleJointArmParams SpecInitialCondition(FlexibleJointArmParams base = {},
                                                     const Vec2& x_tool = Vec2(0.40, -0.40));

  const FlexibleJointArmParams& params() const { return params_; }
  InputPortIndex u_port() const { return u_; }
  InputPortIndex F_s_port() const { return F_s_; }

  /// Total energy ½q̇ᵀMq̇ + ½θ̇ᵀH_mθ̇ + ½(θ−q)ᵀK_j(θ−q) + gravity potential,
  /// of the state `x` (8); for tests and diagnostics.
  double Energy(const Eigen::Ref<const Vector>& x) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;
  Vec2 LinkAcceleration(const Context& context) const;  // q̈, reads F_s
  void CalcQ(const Context& c, VectorRef y) const;
  void CalcQd(const Context& c, VectorRef y) const;
  void CalcQdd(const Context& c, VectorRef y) const;
  void CalcTheta(const Context& c, VectorRef y) const;
  void CalcThetad(const Context& c, VectorRef y) const;
  void CalcTauJ(const Context& c, VectorRef y) const;
  void CalcX(const Context& c, VectorRef y) const;
  void CalcXd(const Context& c, VectorRef y) const;
  void CalcXdd(const Context& c, VectorRef y) const;

  FlexibleJointArmParams params_;
  InputPortIndex u_;
  InputPortIndex F_s_;
};

}  // namespace blockwork::robot
