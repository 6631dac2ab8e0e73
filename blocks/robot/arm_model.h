// Rigid-body model of the 2-DOF planar arm with point masses (docs/model.md §1), as
// free functions that the plant block and the controllers share.
//
//   M(q) q̈ + C(q,q̇) q̇ + G(q) = τ_j − Jᵀ(q) F_s       (paper eq. 1, joint space)
//   M(q) b + C(q,q̇) a + G(q) = Y(q, q̇, a, b) p,   p ∈ R⁵ (paper eq. 12, joint space)
// docs/model.md §1 lists every formula. Nothing here allocates.
#pragma once

#include <Eigen/Core>

#include <string>

namespace blockwork::robot {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat25 = Eigen::Matrix<double, 2, 5>;

/// Link geometry and masses (docs/model.md §1). All values SI.
struct ArmGeometry {
  double m1{26.3};
  double m2{15.0};
  double l1{0.44};
  double l2{0.38};
  double g0{9.81};
  /// Throws blockwork::Error naming the block (`kind` '`name`') that holds
  /// this geometry if a mass or length is not finite and > 0 or g0 is not
  /// finite and >= 0.
  void Validate(const std::string& kind, const std::string& name) const;
};

/// p = [(m1+m2) l1², m2 l2², m2 l1 l2, (m1+m2) l1 g0, m2 l2 g0].
Vec5 LinkParameters(const ArmGeometry& g);

/// The sines and cosines every kernel below needs: of q1, q2 and q1 + q2.
/// The libm calls are most of a kernel's cost, so a block that evaluates
/// several kernels at one q computes these once and passes them to each.
struct ArmTrig {
  explicit ArmTrig(const Vec2& q);
  double s1, c1, s2, c2, s12, c12;
};

Mat2 MassMatrix(const ArmGeometry& g, const ArmTrig& t);
/// Christoffel-form C(q, q̇) (Ṁ − 2C skew-symmetric).
Mat2 CoriolisMatrix(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd);
Vec2 Gravity(const ArmGeometry& g, const ArmTrig& t);
Vec2 ForwardKinematics(const ArmGeometry& g, const ArmTrig& t);
Mat2 Jacobian(const ArmGeometry& g, const ArmTrig& t);
Mat2 JacobianDot(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd);
/// Y such that M(q) b + C(q,q̇) a + G(q) = Y p (closed form, 2×5); the
/// geometry enters only through p = LinkParameters(g).
Mat25 Regressor(const ArmTrig& t, const Vec2& qd, const Vec2& a, const Vec2& b);

// The same kernels at q, for single uses (tests, set-up, plots).
inline Mat2 MassMatrix(const ArmGeometry& g, const Vec2& q) { return MassMatrix(g, ArmTrig(q)); }
inline Mat2 CoriolisMatrix(const ArmGeometry& g, const Vec2& q, const Vec2& qd) {
  return CoriolisMatrix(g, ArmTrig(q), qd);
}
inline Vec2 Gravity(const ArmGeometry& g, const Vec2& q) { return Gravity(g, ArmTrig(q)); }
inline Vec2 ForwardKinematics(const ArmGeometry& g, const Vec2& q) {
  return ForwardKinematics(g, ArmTrig(q));
}
inline Mat2 Jacobian(const ArmGeometry& g, const Vec2& q) { return Jacobian(g, ArmTrig(q)); }
inline Mat2 JacobianDot(const ArmGeometry& g, const Vec2& q, const Vec2& qd) {
  return JacobianDot(g, ArmTrig(q), qd);
}

/// Elbow-up (q2 > 0) inverse kinematics of tool position x; throws if out of reach.
Vec2 InverseKinematicsElbowUp(const ArmGeometry& g, const Vec2& x);

}  // namespace blockwork::robot
