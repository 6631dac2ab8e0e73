// Rigid-body model of the 2-DOF planar arm (docs/model.md §1). See arm_model.h.
#include <blockwork/blocks/robot/arm_model.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/types.h>

#include <cmath>
#include <sstream>

namespace blockwork::robot {

void ArmGeometry::Validate(const std::string& kind, const std::string& name) const {
  block_checks::CheckPositive(kind, name, "m1", m1);
  block_checks::CheckPositive(kind, name, "m2", m2);
  block_checks::CheckPositive(kind, name, "l1", l1);
  block_checks::CheckPositive(kind, name, "l2", l2);
  block_checks::CheckNonNegative(kind, name, "g0", g0);
}

Vec5 LinkParameters(const ArmGeometry& g) {
  Vec5 p;
  p << (g.m1 + g.m2) * g.l1 * g.l1, g.m2 * g.l2 * g.l2, g.m2 * g.l1 * g.l2,
      (g.m1 + g.m2) * g.l1 * g.g0, g.m2 * g.l2 * g.g0;
  return p;
}

ArmTrig::ArmTrig(const Vec2& q)
    : s1(std::sin(q(0))), c1(std::cos(q(0))), s2(std::sin(q(1))), c2(std::cos(q(1))),
      s12(std::sin(q(0) + q(1))), c12(std::cos(q(0) + q(1))) {}

Mat2 MassMatrix(const ArmGeometry& g, const ArmTrig& t) {
  const double a = (g.m1 + g.m2) * g.l1 * g.l1;
  const double b = g.m2 * g.l2 * g.l2;
  const double h = g.m2 * g.l1 * g.l2;
  Mat2 M;
  M << a + b + 2.0 * h * t.c2, b + h * t.c2,
       b + h * t.c2, b;
  return M;
}

Mat2 CoriolisMatrix(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd) {
  // Christoffel form: C = h s2 [[−q̇2, −(q̇1+q̇2)], [q̇1, 0]], h = m2 l1 l2.
  const double hs = g.m2 * g.l1 * g.l2 * t.s2;
  Mat2 C;
  C << -hs * qd(1), -hs * (qd(0) + qd(1)),
        hs * qd(0), 0.0;
  return C;
}

Vec2 Gravity(const ArmGeometry& g, const ArmTrig& t) {
  return Vec2((g.m1 + g.m2) * g.g0 * g.l1 * t.c1 + g.m2 * g.g0 * g.l2 * t.c12,
              g.m2 * g.g0 * g.l2 * t.c12);
}

Vec2 ForwardKinematics(const ArmGeometry& g, const ArmTrig& t) {
  return Vec2(g.l1 * t.c1 + g.l2 * t.c12, g.l1 * t.s1 + g.l2 * t.s12);
}

Mat2 Jacobian(const ArmGeometry& g, const ArmTrig& t) {
  Mat2 J;
  J << -g.l1 * t.s1 - g.l2 * t.s12, -g.l2 * t.s12,
        g.l1 * t.c1 + g.l2 * t.c12,  g.l2 * t.c12;
  return J;
}

Mat2 JacobianDot(const ArmGeometry& g, const ArmTrig& t, const Vec2& qd) {
  const double w12 = qd(0) + qd(1);
  Mat2 Jd;
  Jd << -g.l1 * t.c1 * qd(0) - g.l2 * t.c12 * w12, -g.l2 * t.c12 * w12,
        -g.l1 * t.s1 * qd(0) - g.l2 * t.s12 * w12, -g.l2 * t.s12 * w12;
  return Jd;
}

Mat25 Regressor(const ArmTrig& t, const Vec2& qd, const Vec2& a, const Vec2& b) {
  // Columns multiply p = [(m1+m2)l1², m2 l2², m2 l1 l2, (m1+m2) l1 g0, m2 l2 g0];
  // the geometry enters only through p, so Y takes none.
  Mat25 Y;
  Y << b(0), b(0) + b(1), t.c2 * (2.0 * b(0) + b(1)) - t.s2 * (qd(1) * a(0) + (qd(0) + qd(1)) * a(1)),
           t.c1, t.c12,
       0.0, b(0) + b(1), t.c2 * b(0) + t.s2 * qd(0) * a(0), 0.0, t.c12;
  return Y;
}

Vec2 InverseKinematicsElbowUp(const ArmGeometry& g, const Vec2& x) {
  const double r2 = x.squaredNorm();
  const double c2 = (r2 - g.l1 * g.l1 - g.l2 * g.l2) / (2.0 * g.l1 * g.l2);
  if (!(c2 >= -1.0 && c2 <= 1.0)) {
    std::ostringstream os;
    os << "InverseKinematicsElbowUp: tool position (" << x(0) << ", " << x(1)
       << ") is out of reach (distance " << std::sqrt(r2) << " m, reach ["
       << std::abs(g.l1 - g.l2) << ", " << g.l1 + g.l2 << "] m)";
    throw Error(os.str());
  }
  const double q2 = std::acos(c2);  // in [0, π]: elbow up
  const double s2 = std::sin(q2);
  const double q1 = std::atan2(x(1), x(0)) - std::atan2(g.l2 * s2, g.l1 + g.l2 * c2);
  return Vec2(q1, q2);
}

}  // namespace blockwork::robot
