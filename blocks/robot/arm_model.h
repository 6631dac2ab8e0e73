// Rigid-body model of the 2-DOF planar arm with point masses (spec §1), as
// free functions that the plant block and the controllers share.
//
//   M(q) q̈ + C(q,q̇) q̇ + G(q) = τ_j − Jᵀ(q) F_s       (paper eq. 1, joint space)
//   M(q) b + C(q,q̇) a + G(q) = Y(q, q̇, a, b) p,   p ∈ R⁵ (paper eq. 12, joint space)
// docs/model.md §1 lists every formula. Nothing here allocates.
#pragma once

#include <Eigen/Core>

namespace blockwork::robot {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat25 = Eigen::Matrix<double, 2, 5>;

/// Link geometry and masses (spec §1 table). All values SI.
struct ArmGeometry {
  double m1{26.3};
  double m2{15.0};
  double l1{0.44};
  double l2{0.38};
  double g0{9.81};
  /// Throws blockwork::Error if a mass or length is not positive or g0 < 0.
  void Validate(const char* who) const;
};

/// p = [(m1+m2) l1², m2 l2², m2 l1 l2, (m1+m2) l1 g0, m2 l2 g0].
Vec5 LinkParameters(const ArmGeometry& g);

Mat2 MassMatrix(const ArmGeometry& g, const Vec2& q);
/// Christoffel-form C(q, q̇) (Ṁ − 2C skew-symmetric).
Mat2 CoriolisMatrix(const ArmGeometry& g, const Vec2& q, const Vec2& qd);
Vec2 Gravity(const ArmGeometry& g, const Vec2& q);
Vec2 ForwardKinematics(const ArmGeometry& g, const Vec2& q);
Mat2 Jacobian(const ArmGeometry& g, const Vec2& q);
Mat2 JacobianDot(const ArmGeometry& g, const Vec2& q, const Vec2& qd);
/// Y such that M(q) b + C(q,q̇) a + G(q) = Y p (closed form, 2×5).
Mat25 Regressor(const ArmGeometry& g, const Vec2& q, const Vec2& qd, const Vec2& a, const Vec2& b);
/// Elbow-up (q2 > 0) inverse kinematics of tool position x; throws if out of reach.
Vec2 InverseKinematicsElbowUp(const ArmGeometry& g, const Vec2& x);

}  // namespace blockwork::robot
