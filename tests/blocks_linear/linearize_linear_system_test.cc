// Linearize on the linear blocks: it must give back their own matrices
// (continuous) and the tick map of their discrete state (discrete).
#include <blockwork/blocks/linear/linear_system.h>
#include <blockwork/blocks/linear/transfer_function.h>
#include <blockwork/framework/analysis/linearize.h>

#include <gtest/gtest.h>

#include <complex>

namespace blockwork {
namespace {

double MaxDiff(const Matrix& a, const Matrix& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(LinearizeLinearSystem, ContinuousGivesBackABCD) {
  Matrix A(3, 3), B(3, 2), C(2, 3), D(2, 2);
  A << -1, 2, 0, -3, -0.5, 1, 0.25, 0, -2;
  B << 1, 0, 0, 2, -1, 1;
  C << 1, 0, 1, 0, 3, -1;
  D << 0.5, 0, 0, -2;
  LinearSystem sys(A, B, C, D);
  auto context = sys.CreateDefaultContext();
  context->get_mutable_continuous_state() << 10.0, -20.0, 3.0;  // anywhere: the system is linear
  context->FixInputPortValue(sys.u(), Vector::Constant(2, 7.0));
  const Linearization lin = Linearize(sys, *context);
  EXPECT_LT(MaxDiff(lin.A, A), 1e-9);
  EXPECT_LT(MaxDiff(lin.B, B), 1e-9);
  EXPECT_LT(MaxDiff(lin.C, C), 1e-9);
  EXPECT_LT(MaxDiff(lin.D, D), 1e-9);
  EXPECT_TRUE(lin.warnings.empty());
  // The frequency response of the linearization is the system's own.
  const double w = 1.7;
  const std::complex<double> s(0.0, w);
  const Eigen::MatrixXcd G = C.cast<std::complex<double>>() *
                                 (s * Eigen::MatrixXcd::Identity(3, 3) - A.cast<std::complex<double>>())
                                     .inverse() *
                                 B.cast<std::complex<double>>() +
                             D.cast<std::complex<double>>();
  const FrequencyResponseData bode = FrequencyResponse(lin, Vector::Constant(1, w));
  EXPECT_LT((bode.response[0] - G).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(LinearizeLinearSystem, DiscreteGivesTheTickMapOfTheTwoHalves) {
  // The discrete state is [x[k]; x[k+1]]: a tick moves the second half into
  // the first and computes A x[k+1] + B u into the second, so the tick map is
  // [0 I; 0 A], [0; B], [C 0], D: the system's transfer function times 1/z,
  // the sample that a block updated at the same tick sees later.
  Matrix A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0.5, 0.25, -0.125, 0.75;
  B << 1, 0.5;
  C << 2, -1;
  D << 0.25;
  LinearSystem sys(A, B, C, D, 0.01);
  auto context = sys.CreateDefaultContext();
  context->FixInputPortValue(sys.u(), Vector::Constant(1, 1.0));
  const Linearization lin = Linearize(sys, *context);
  ASSERT_TRUE(lin.is_discrete());
  EXPECT_EQ(lin.period, 0.01);
  Matrix A2 = Matrix::Zero(4, 4), B2 = Matrix::Zero(4, 1), C2 = Matrix::Zero(1, 4);
  A2.topRightCorner(2, 2) = Matrix::Identity(2, 2);
  A2.bottomRightCorner(2, 2) = A;
  B2.bottomRows(2) = B;
  C2.leftCols(2) = C;
  EXPECT_LT(MaxDiff(lin.A, A2), 1e-10);  // rounding of a difference with h = 6e-6
  EXPECT_LT(MaxDiff(lin.B, B2), 1e-10);
  EXPECT_LT(MaxDiff(lin.C, C2), 1e-10);
  EXPECT_LT(MaxDiff(lin.D, D), 1e-10);
  // Its poles: A's, and the 1/z's double zero (a double root moves by the
  // square root of the matrix's rounding: 1e-5 for 1e-10).
  const Eigen::VectorXcd poles = Eigenvalues(lin.A);
  const Eigen::VectorXcd own = Eigenvalues(A);
  EXPECT_NEAR(std::abs(poles[0] - own[0]), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(poles[1] - own[1]), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(poles[2]), 0.0, 1e-4);
  EXPECT_NEAR(std::abs(poles[3]), 0.0, 1e-4);
}

TEST(LinearizeLinearSystem, TransferFunctionPolesAreTheDenominatorsRoots) {
  // (s + 3) / (s^2 + 2 s + 5): poles -1 +- 2j.
  Vector num(2), den(3);
  num << 1, 3;
  den << 1, 2, 5;
  TransferFunction tf(num, den);
  auto context = tf.CreateDefaultContext();
  context->FixInputPortValue(InputPortIndex(0), Vector::Zero(1));
  const Eigen::VectorXcd poles = Eigenvalues(Linearize(tf, *context).A);
  ASSERT_EQ(poles.size(), 2);
  EXPECT_NEAR(poles[0].real(), -1.0, 1e-9);
  EXPECT_NEAR(poles[0].imag(), 2.0, 1e-9);
  EXPECT_NEAR(poles[1].imag(), -2.0, 1e-9);
}

}  // namespace
}  // namespace blockwork
