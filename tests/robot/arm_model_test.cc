// Tests of the rigid-body arm model (docs/model.md §1): regressor identity,
// Christoffel structure, gravity as a potential gradient, kinematics.
#include <blockwork/blocks/robot/arm_model.h>

#include <blockwork/framework/types.h>

#include "support/error_of.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace blockwork::robot {
namespace {

class ArmModelTest : public ::testing::Test {
 protected:
  Vec2 RandomVec(double scale) {
    std::uniform_real_distribution<double> d(-scale, scale);
    return Vec2(d(rng_), d(rng_));
  }
  ArmGeometry g_;
  std::mt19937 rng_{12345};
};

// Potential energy of the two point masses; G must be its gradient.
double Potential(const ArmGeometry& g, const Vec2& q) {
  const double y1 = g.l1 * std::sin(q(0));
  const double y2 = y1 + g.l2 * std::sin(q(0) + q(1));
  return g.g0 * (g.m1 * y1 + g.m2 * y2);
}

TEST_F(ArmModelTest, LinkParametersMatchSpecValues) {
  const Vec5 p = LinkParameters(g_);
  const double expected[5] = {7.99568, 2.166, 2.508, 178.26732, 55.917};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(p(i), expected[i], 1e-12 * expected[i]) << i;
}

// The kernels' shared sines and cosines are libm's own values, bit for bit,
// so computing them once changes no result.
TEST_F(ArmModelTest, TrigIsExactlyLibmOfTheThreeAngles) {
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(4.0);
    const ArmTrig t(q);
    EXPECT_EQ(t.s1, std::sin(q(0)));
    EXPECT_EQ(t.c1, std::cos(q(0)));
    EXPECT_EQ(t.s2, std::sin(q(1)));
    EXPECT_EQ(t.c2, std::cos(q(1)));
    EXPECT_EQ(t.s12, std::sin(q(0) + q(1)));
    EXPECT_EQ(t.c12, std::cos(q(0) + q(1)));
  }
}

TEST_F(ArmModelTest, MassMatrixMatchesSpecEntriesAndIsPositiveDefinite) {
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI);
    const Mat2 M = MassMatrix(g_, q);
    const double c2 = std::cos(q(1));
    const double m1 = g_.m1, m2 = g_.m2, l1 = g_.l1, l2 = g_.l2;
    EXPECT_NEAR(M(0, 0), (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * c2, 1e-12);
    EXPECT_NEAR(M(0, 1), m2 * l2 * l2 + m2 * l1 * l2 * c2, 1e-12);
    EXPECT_EQ(M(0, 1), M(1, 0));
    EXPECT_NEAR(M(1, 1), m2 * l2 * l2, 1e-12);
    EXPECT_GT(M(0, 0), 0.0);
    EXPECT_GT(M.determinant(), 0.0);
  }
}

TEST_F(ArmModelTest, RegressorTimesParametersEqualsDynamics) {
  for (int n = 0; n < 200; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0), a = RandomVec(5.0), b = RandomVec(50.0);
    const Vec2 lhs = Regressor(ArmTrig(q), qd, a, b) * LinkParameters(g_);
    const Vec2 Mb = MassMatrix(g_, q) * b, Ca = CoriolisMatrix(g_, q, qd) * a, G = Gravity(g_, q);
    const Vec2 rhs = Mb + Ca + G;
    const double scale = Mb.norm() + Ca.norm() + G.norm();
    EXPECT_LE((lhs - rhs).norm(), 1e-12 * scale) << "sample " << n;
  }
}

TEST_F(ArmModelTest, RegressorHoldsForOtherGeometries) {
  // The regressor must not depend on the default masses: scale them.
  ArmGeometry g{3.0, 1.5, 0.7, 0.2, 1.62};
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0), a = RandomVec(5.0), b = RandomVec(50.0);
    const Vec2 rhs = MassMatrix(g, q) * b + CoriolisMatrix(g, q, qd) * a + Gravity(g, q);
    EXPECT_LE((Regressor(ArmTrig(q), qd, a, b) * LinkParameters(g) - rhs).norm(), 1e-12 * (1 + rhs.norm()));
  }
}

TEST_F(ArmModelTest, CoriolisTimesVelocityMatchesSpecFormula) {
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0);
    const double h = g_.m2 * g_.l1 * g_.l2, s2 = std::sin(q(1));
    const Vec2 expected(-h * s2 * (2 * qd(0) * qd(1) + qd(1) * qd(1)), h * s2 * qd(0) * qd(0));
    EXPECT_LE((CoriolisMatrix(g_, q, qd) * qd - expected).norm(), 1e-12 * (1 + expected.norm()));
  }
}

TEST_F(ArmModelTest, CoriolisIsTheChristoffelFormOfM) {
  // C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k, with ∂M by central differences.
  const double eps = 1e-6;
  for (int n = 0; n < 20; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0);
    Mat2 dM[2];
    for (int k = 0; k < 2; ++k) {
      const Vec2 e = Vec2::Unit(k) * eps;
      dM[k] = (MassMatrix(g_, q + e) - MassMatrix(g_, q - e)) / (2 * eps);
    }
    Mat2 C = Mat2::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd(k);
    EXPECT_LE((CoriolisMatrix(g_, q, qd) - C).norm(), 1e-7 * (1 + C.norm())) << "sample " << n;
  }
}

TEST_F(ArmModelTest, MdotMinusTwoCIsSkewSymmetric) {
  const double eps = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0);
    // Ṁ = dM/dt along q̇, by central differences (error O(eps²)).
    const Mat2 Mdot = (MassMatrix(g_, q + eps * qd) - MassMatrix(g_, q - eps * qd)) / (2 * eps);
    const Mat2 N = Mdot - 2.0 * CoriolisMatrix(g_, q, qd);
    EXPECT_LE((N + N.transpose()).norm(), 1e-7 * (1 + N.norm())) << "sample " << n;
    // Closed form: Ṁ = −m2 l1 l2 s2 q̇2 [[2, 1], [1, 0]]; N must be exactly skew.
    const double h = g_.m2 * g_.l1 * g_.l2 * std::sin(q(1)) * qd(1);
    Mat2 Mdot_exact;
    Mdot_exact << -2 * h, -h, -h, 0.0;
    const Mat2 N_exact = Mdot_exact - 2.0 * CoriolisMatrix(g_, q, qd);
    EXPECT_LE((N_exact + N_exact.transpose()).norm(), 1e-12 * (1 + N_exact.norm()));
    EXPECT_LE((Mdot - Mdot_exact).norm(), 1e-7 * (1 + Mdot_exact.norm()));
  }
}

TEST_F(ArmModelTest, GravityIsTheGradientOfThePotential) {
  const double eps = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI);
    Vec2 grad;
    for (int k = 0; k < 2; ++k) {
      const Vec2 e = Vec2::Unit(k) * eps;
      grad(k) = (Potential(g_, q + e) - Potential(g_, q - e)) / (2 * eps);
    }
    EXPECT_LE((Gravity(g_, q) - grad).norm(), 1e-6 * (1 + grad.norm()));
  }
}

TEST_F(ArmModelTest, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  const double eps = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI);
    Mat2 J_fd;
    for (int k = 0; k < 2; ++k) {
      const Vec2 e = Vec2::Unit(k) * eps;
      J_fd.col(k) = (ForwardKinematics(g_, q + e) - ForwardKinematics(g_, q - e)) / (2 * eps);
    }
    EXPECT_LE((Jacobian(g_, q) - J_fd).norm(), 1e-9);
  }
}

TEST_F(ArmModelTest, JacobianDotMatchesFiniteDifferencesOfJacobianAlongVelocity) {
  const double eps = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const Vec2 q = RandomVec(M_PI), qd = RandomVec(5.0);
    const Mat2 Jd_fd = (Jacobian(g_, q + eps * qd) - Jacobian(g_, q - eps * qd)) / (2 * eps);
    EXPECT_LE((JacobianDot(g_, q, qd) - Jd_fd).norm(), 1e-8 * (1 + Jd_fd.norm()));
  }
}

TEST_F(ArmModelTest, ForwardKinematicsOfKnownPoses) {
  EXPECT_LE((ForwardKinematics(g_, Vec2(0, 0)) - Vec2(0.82, 0.0)).norm(), 1e-15);
  EXPECT_LE((ForwardKinematics(g_, Vec2(M_PI / 2, -M_PI / 2)) - Vec2(0.38, 0.44)).norm(), 1e-15);
}

TEST_F(ArmModelTest, InverseKinematicsElbowUpOfTheSpecStart) {
  const Vec2 q = InverseKinematicsElbowUp(g_, Vec2(0.40, -0.40));
  EXPECT_NEAR(q(0), -1.5206548625, 1e-10);
  EXPECT_NEAR(q(1), 1.6246501056, 1e-10);
  EXPECT_LE((ForwardKinematics(g_, q) - Vec2(0.40, -0.40)).norm(), 1e-15);
  const Vec2 G = Gravity(g_, q);
  EXPECT_NEAR(G(0), 64.5497, 1e-4);
  EXPECT_NEAR(G(1), 55.6149, 1e-4);
}

TEST_F(ArmModelTest, InverseKinematicsRoundTripsAndIsElbowUp) {
  for (int n = 0; n < 100; ++n) {
    Vec2 q = RandomVec(M_PI);
    q(1) = std::abs(q(1)) + 0.05;  // elbow up, away from the straight arm
    if (q(1) > M_PI - 0.05) q(1) = M_PI - 0.05;
    const Vec2 x = ForwardKinematics(g_, q);
    const Vec2 q_ik = InverseKinematicsElbowUp(g_, x);
    EXPECT_GT(q_ik(1), 0.0);
    EXPECT_LE((ForwardKinematics(g_, q_ik) - x).norm(), 1e-12);
    // Same pose up to 2π in q1.
    EXPECT_NEAR(std::remainder(q_ik(0) - q(0), 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(q_ik(1), q(1), 1e-9);
  }
}

TEST_F(ArmModelTest, InverseKinematicsOutOfReachThrows) {
  EXPECT_THROW(InverseKinematicsElbowUp(g_, Vec2(0.9, 0.0)), Error);
  EXPECT_THROW(InverseKinematicsElbowUp(g_, Vec2(0.01, 0.0)), Error);  // inside l1 − l2
}

TEST_F(ArmModelTest, GeometryValidationNamesTheParameter) {
  ArmGeometry g;
  EXPECT_EQ(test::ErrorOf([&] { g.Validate("Arm", "a"); }), "(no error)");
  g.l2 = -0.1;
  EXPECT_EQ(test::ErrorOf([&] { g.Validate("Arm", "a"); }),
            "Arm 'a': parameter 'l2' is -0.1; expected a finite value > 0");
  ArmGeometry g2;
  g2.g0 = -1.0;
  EXPECT_EQ(test::ErrorOf([&] { g2.Validate("Arm", "x"); }),
            "Arm 'x': parameter 'g0' is -1; expected a finite value >= 0");
  g2.g0 = 0.0;  // gravity off is allowed
  EXPECT_EQ(test::ErrorOf([&] { g2.Validate("Arm", "x"); }), "(no error)");
}

}  // namespace
}  // namespace blockwork::robot
