// Rigid-body model of the 2-DOF planar arm with point masses (docs/model.md §1), as
// free functions that the plant block and the controllers share.
//
//   M(q) q̈ + C(q,q̇) q̇ + G(q) = τ_j − Jᵀ(q) F_s       (paper eq. 1, joint space)
//   M(q) b + C(q,q̇) a + G(q) = Y(q, q̇, a, b) p,   p ∈ R⁵ (paper eq. 12, joint space)
// docs/model.md §1 lists every formula. Nothing here allocates.
#pragma once

#include <Eigen/Core>

#include <string>

/// The blocks of the flexible-joint robot loop and their model functions
/// (docs/model.md §1–§9).
namespace blockwork::robot {

/// A 2-vector: joint angles, a tool position, a force, a diagonal.
using Vec2 = Eigen::Vector2d;
/// A 2×2 matrix: M, C, J, J̇.
using Mat2 = Eigen::Matrix2d;
/// A 5-vector: the link parameters p of eq. 12 and their estimate p̂.
using Vec5 = Eigen::Matrix<double, 5, 1>;
/// A 2×5 matrix: the regressor Y of eq. 12.
using Mat25 = Eigen::Matrix<double, 2, 5>;

/// Link geometry and masses (docs/model.md §1). All values SI.
struct ArmGeometry {
  double m1{26.3};  ///< m1, point mass at the end of link 1 [kg], finite and > 0.
  double m2{15.0};  ///< m2, point mass at the end of link 2, the tool [kg], finite and > 0.
  double l1{0.44};  ///< l1, length of link 1 [m], finite and > 0.
  double l2{0.38};  ///< l2, length of link 2 [m], finite and > 0.
  double g0{9.81};  ///< g0, gravity acceleration along −y [m/s²], finite and ≥ 0 (0: none).
  /// Throws blockwork::Error naming the block (`kind` '`name`') that holds
  /// this geometry if a mass or length is not finite and > 0 or g0 is not
  /// finite and >= 0.
  void Validate(const std::string& kind, const std::string& name) const;
};

/// The link parameters of eq. 12 (docs/model.md §1):
/// p = [(m1+m2) l1², m2 l2², m2 l1 l2, (m1+m2) l1 g0, m2 l2 g0].
Vec5 LinkParameters(const ArmGeometry& g);

/// The sines and cosines every kernel below needs: of q1, q2 and q1 + q2.
/// The libm calls are most of a kernel's cost (docs/performance.md), so a
/// block that evaluates several kernels at one q computes these once and
/// passes them to each.
struct ArmTrig {
  /// The six values at joint angles q [rad], by std::sin and std::cos.
  explicit ArmTrig(const Vec2& q);
  double s1, c1, s2, c2, s12, c12;
  /// \var s1
  /// sin q1.
  /// \var c1
  /// cos q1.
  /// \var s2
  /// sin q2.
  /// \var c2
  /// cos q2.
  /// \var s12
  /// sin(q1 + q2).
  /// \var c12
  /// cos(q1 + q2).
};

/// M(q), the link inertia matrix [kg m²] (docs/model.md §1); symmetric
/// positive definite for every q of a valid geometry.
Mat2 MassMatrix(const ArmGeometry& g, const ArmTrig& t);
/// Christoffel-form C(q, q̇) (Ṁ − 2C skew-symmetric).
Mat2 CoriolisMatrix(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd);
/// G(q), the gravity torques [N m]: the gradient of the two masses' potential.
Vec2 Gravity(const ArmGeometry& g, const ArmTrig& t);
/// The tool position x = FK(q) = l1 [c1, s1] + l2 [c12, s12] [m].
Vec2 ForwardKinematics(const ArmGeometry& g, const ArmTrig& t);
/// The tool Jacobian J(q) = ∂FK/∂q, so ẋ = J q̇ [m/rad].
Mat2 Jacobian(const ArmGeometry& g, const ArmTrig& t);
/// J̇(q, q̇), the time derivative of J along q̇, so ẍ = J q̈ + J̇ q̇.
Mat2 JacobianDot(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd);
/// Y such that M(q) b + C(q,q̇) a + G(q) = Y p (closed form, 2×5); the
/// geometry enters only through p = LinkParameters(g).
Mat25 Regressor(const ArmTrig& t, const Vec2& qd, const Vec2& a, const Vec2& b);

// The same kernels at q, for single uses (tests, set-up, plots).
/// M(q) at joint angles q; computes its own ArmTrig.
inline Mat2 MassMatrix(const ArmGeometry& g, const Vec2& q) { return MassMatrix(g, ArmTrig(q)); }
/// C(q, q̇) at joint angles q; computes its own ArmTrig.
inline Mat2 CoriolisMatrix(const ArmGeometry& g, const Vec2& q, const Vec2& qd) {
  return CoriolisMatrix(g, ArmTrig(q), qd);
}
/// G(q) at joint angles q; computes its own ArmTrig.
inline Vec2 Gravity(const ArmGeometry& g, const Vec2& q) { return Gravity(g, ArmTrig(q)); }
/// FK(q) at joint angles q; computes its own ArmTrig.
inline Vec2 ForwardKinematics(const ArmGeometry& g, const Vec2& q) {
  return ForwardKinematics(g, ArmTrig(q));
}
/// J(q) at joint angles q; computes its own ArmTrig.
inline Mat2 Jacobian(const ArmGeometry& g, const Vec2& q) { return Jacobian(g, ArmTrig(q)); }
/// J̇(q, q̇) at joint angles q; computes its own ArmTrig.
inline Mat2 JacobianDot(const ArmGeometry& g, const Vec2& q, const Vec2& qd) {
  return JacobianDot(g, ArmTrig(q), qd);
}

/// Elbow-up (q2 ∈ [0, π]) inverse kinematics of tool position x [m]; throws
/// blockwork::Error if x is out of reach (|x| outside [|l1 − l2|, l1 + l2]).
Vec2 InverseKinematicsElbowUp(const ArmGeometry& g, const Vec2& x);

}  // namespace blockwork::robot
