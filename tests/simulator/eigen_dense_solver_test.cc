// The Eigen-backed SUNDIALS dense linear solver (framework/sundials/eigen_dense_solver.h):
// through the SUNLinearSolver API directly (against known solutions, Eigen
// and SUNDIALS' own SUNLinSol_Dense), inside CVODE BDF and ARKODE ESDIRK on a
// stiff linear ODE with a closed-form solution (the same answer as with
// SUNLinSol_Dense, to the integration error), without heap allocation in
// setup and solve.
#include <blockwork/framework/sundials/eigen_dense_solver.h>
#include <blockwork/framework/types.h>
#include "support/allocation_counter.h"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace blockwork::simtest {
namespace {

// SUNDIALS objects for one n x n system, freed on scope exit.
struct Fixture {
  explicit Fixture(int n) : n(n) {
    SUNContext_Create(nullptr, &ctx);
    A = SUNDenseMatrix(n, n, ctx);
    x = N_VNew_Serial(n, ctx);
    b = N_VNew_Serial(n, ctx);
  }
  ~Fixture() {
    N_VDestroy(x);
    N_VDestroy(b);
    SUNMatDestroy(A);
    SUNContext_Free(&ctx);
  }
  Eigen::Map<Matrix> a() { return Eigen::Map<Matrix>(SUNDenseMatrix_Data(A), n, n); }
  Eigen::Map<Vector> xv() { return Eigen::Map<Vector>(N_VGetArrayPointer(x), n); }
  Eigen::Map<Vector> bv() { return Eigen::Map<Vector>(N_VGetArrayPointer(b), n); }
  int n;
  SUNContext ctx{nullptr};
  SUNMatrix A{nullptr};
  N_Vector x{nullptr}, b{nullptr};
};

// A deterministic, well-conditioned but non-symmetric matrix that needs
// pivoting (small diagonal in the first rows).
Matrix TestMatrix(int n) {
  std::uint32_t state = 12345;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / static_cast<double>(1u << 24) - 0.5;
  };
  Matrix m(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m(i, j) = next();
  for (int i = 0; i < n; ++i) m(i, i) += (i < n / 2 ? 1e-3 : 3.0);
  return m;
}

TEST(EigenDenseSolver, SolvesKnownSystemsLikeEigenAndSundialsDense) {
  for (int n : {1, 2, 5, 25, 40}) {
    Fixture f(n);
    SUNLinearSolver ls = NewEigenDenseLinearSolver(f.x, f.A, f.ctx);
    ASSERT_NE(ls, nullptr);
    EXPECT_EQ(SUNLinSolGetType(ls), SUNLINEARSOLVER_DIRECT);
    EXPECT_EQ(SUNLinSolGetID(ls), SUNLINEARSOLVER_CUSTOM);
    long lrw = 0, liw = 0;
    EXPECT_EQ(SUNLinSolSpace(ls, &lrw, &liw), SUNLS_SUCCESS);
    EXPECT_EQ(lrw, static_cast<long>(n) * n + n);
    ASSERT_EQ(SUNLinSolInitialize(ls), SUNLS_SUCCESS);

    const Matrix m = TestMatrix(n);
    Vector x_true(n);
    for (int i = 0; i < n; ++i) x_true[i] = 1.0 + 0.25 * i - 0.01 * i * i;
    const Vector rhs = m * x_true;
    f.a() = m;
    ASSERT_EQ(SUNLinSolSetup(ls, f.A), SUNLS_SUCCESS);
    EXPECT_EQ(f.a(), m) << "setup must not change the matrix";
    f.bv() = rhs;
    ASSERT_EQ(SUNLinSolSolve(ls, f.A, f.x, f.b, 0.0), SUNLS_SUCCESS);
    EXPECT_EQ(SUNLinSolLastFlag(ls), SUNLS_SUCCESS);
    EXPECT_EQ(f.bv(), rhs) << "solve must not change b";
    const Vector x = f.xv();
    EXPECT_LT((x - x_true).cwiseAbs().maxCoeff(), 1e-10 * x_true.cwiseAbs().maxCoeff()) << n;
    // The same operations as Eigen's own solve: the same bits.
    const Vector x_eigen = m.partialPivLu().solve(rhs);
    EXPECT_EQ(x, x_eigen) << n;
    // x and b the same vector.
    ASSERT_EQ(SUNLinSolSolve(ls, f.A, f.b, f.b, 0.0), SUNLS_SUCCESS);
    EXPECT_EQ(Vector(f.bv()), x_eigen) << n;

    // SUNDIALS' own dense solver on the same system.
    Fixture g(n);
    g.a() = m;
    SUNLinearSolver dense = SUNLinSol_Dense(g.x, g.A, g.ctx);
    ASSERT_EQ(SUNLinSolInitialize(dense), SUNLS_SUCCESS);
    ASSERT_EQ(SUNLinSolSetup(dense, g.A), SUNLS_SUCCESS);
    g.bv() = rhs;
    ASSERT_EQ(SUNLinSolSolve(dense, g.A, g.x, g.b, 0.0), SUNLS_SUCCESS);
    EXPECT_LT((Vector(g.xv()) - x).cwiseAbs().maxCoeff(), 1e-12 * x_true.cwiseAbs().maxCoeff()) << n;
    EXPECT_EQ(EigenDenseLinearSolverSetups(dense), -1) << "not ours";
    SUNLinSolFree(dense);

    EXPECT_EQ(EigenDenseLinearSolverSetups(ls), 1);
    EXPECT_EQ(EigenDenseLinearSolverSolves(ls), 2);
    EXPECT_EQ(SUNLinSolFree(ls), SUNLS_SUCCESS);
  }
}

TEST(EigenDenseSolver, EigenMatrixOpsMatchSundialsOnesAndSurviveCloning) {
  const int n = 7;
  Fixture ours(n), theirs(n);
  ASSERT_TRUE(UseEigenDenseMatrixOps(ours.A));
  ours.a() = TestMatrix(n);
  theirs.a() = TestMatrix(n);
  // A = c A + I, as CVODE forms I - gamma J.
  ASSERT_EQ(SUNMatScaleAddI(-0.37, ours.A), SUNMAT_SUCCESS);
  ASSERT_EQ(SUNMatScaleAddI(-0.37, theirs.A), SUNMAT_SUCCESS);
  EXPECT_EQ((ours.a() - theirs.a()).cwiseAbs().maxCoeff(), 0.0);
  Matrix expected = -0.37 * TestMatrix(n);
  expected.diagonal().array() += 1.0;
  EXPECT_LT((ours.a() - expected).cwiseAbs().maxCoeff(), 1e-15);
  // A clone (CVODE's saved Jacobian) has the Eigen ops too, and copies.
  SUNMatrix saved = SUNMatClone(ours.A);
  ASSERT_NE(saved, nullptr);
  EXPECT_EQ(saved->ops->scaleaddi, ours.A->ops->scaleaddi);
  ASSERT_EQ(SUNMatCopy(ours.A, saved), SUNMAT_SUCCESS);
  EXPECT_EQ((Eigen::Map<Matrix>(SUNDenseMatrix_Data(saved), n, n) - ours.a()).cwiseAbs().maxCoeff(), 0.0);
  // Shapes that do not match are refused, not overrun.
  Fixture small(n - 1);
  EXPECT_EQ(SUNMatCopy(ours.A, small.A), SUNMAT_ILL_INPUT);
  SUNMatDestroy(saved);
  SUNMatrix band = SUNBandMatrix(n, 1, 1, ours.ctx);
  EXPECT_FALSE(UseEigenDenseMatrixOps(band));
  SUNMatDestroy(band);
}

TEST(EigenDenseSolver, SingularMatrixIsARecoverableLuFailureLikeSundialsDense) {
  // Second pivot exactly zero after elimination (column 2 = 2 x column 1).
  Matrix m(2, 2);
  m << 1, 2, 2, 4;
  for (bool eigen : {true, false}) {
    Fixture f(2);
    f.a() = m;
    SUNLinearSolver ls = eigen ? NewEigenDenseLinearSolver(f.x, f.A, f.ctx) : SUNLinSol_Dense(f.x, f.A, f.ctx);
    ASSERT_EQ(SUNLinSolInitialize(ls), SUNLS_SUCCESS);
    const int flag = SUNLinSolSetup(ls, f.A);
    EXPECT_EQ(flag, SUNLS_LUFACT_FAIL) << (eigen ? "eigen" : "sundials");
    EXPECT_GT(flag, 0) << "recoverable";
    EXPECT_EQ(SUNLinSolLastFlag(ls), 2) << "the column of the zero pivot, 1-based";
    SUNLinSolFree(ls);
  }
  // A zero first column, and a non-finite entry.
  Fixture f(3);
  SUNLinearSolver ls = NewEigenDenseLinearSolver(f.x, f.A, f.ctx);
  f.a() = Matrix::Identity(3, 3);
  f.a().col(0).setZero();
  EXPECT_EQ(SUNLinSolSetup(ls, f.A), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(ls), 1);
  EXPECT_EQ(SUNLinSolSolve(ls, f.A, f.x, f.b, 0.0), SUNLS_ILL_INPUT) << "no factorization to solve with";
  f.a() = Matrix::Identity(3, 3);
  f.a()(2, 2) = std::nan("");
  EXPECT_EQ(SUNLinSolSetup(ls, f.A), SUNLS_LUFACT_FAIL);
  // And it recovers on a good matrix.
  f.a() = 2 * Matrix::Identity(3, 3);
  EXPECT_EQ(SUNLinSolSetup(ls, f.A), SUNLS_SUCCESS);
  f.bv() = Vector::Ones(3);
  EXPECT_EQ(SUNLinSolSolve(ls, f.A, f.x, f.b, 0.0), SUNLS_SUCCESS);
  EXPECT_EQ(Vector(f.xv()), Vector::Constant(3, 0.5));
  SUNLinSolFree(ls);
}

TEST(EigenDenseSolver, RejectsWhatItCannotSolve) {
  Fixture f(3);
  SUNMatrix band = SUNBandMatrix(3, 1, 1, f.ctx);
  EXPECT_EQ(NewEigenDenseLinearSolver(f.x, band, f.ctx), nullptr);
  SUNMatrix rect = SUNDenseMatrix(3, 2, f.ctx);
  EXPECT_EQ(NewEigenDenseLinearSolver(f.x, rect, f.ctx), nullptr);
  N_Vector short_vector = N_VNew_Serial(2, f.ctx);
  EXPECT_EQ(NewEigenDenseLinearSolver(short_vector, f.A, f.ctx), nullptr);
  // A matrix of another size at setup is illegal input, not a crash.
  SUNLinearSolver ls = NewEigenDenseLinearSolver(f.x, f.A, f.ctx);
  ASSERT_NE(ls, nullptr);
  SUNMatrix other = SUNDenseMatrix(4, 4, f.ctx);
  EXPECT_EQ(SUNLinSolSetup(ls, other), SUNLS_ILL_INPUT);
  EXPECT_EQ(SUNLinSolSetup(ls, band), SUNLS_ILL_INPUT);
  SUNLinSolFree(ls);
  SUNMatDestroy(other);
  N_VDestroy(short_vector);
  SUNMatDestroy(rect);
  SUNMatDestroy(band);
}

TEST(EigenDenseSolver, SetupAndSolveDoNotAllocate) {
  for (int n : {3, 25, 60}) {  // 60: Eigen's blocked LU path
    Fixture f(n);
    SUNLinearSolver ls = NewEigenDenseLinearSolver(f.x, f.A, f.ctx);
    SUNLinSolInitialize(ls);
    const Matrix m = TestMatrix(n);
    f.a() = m;
    f.bv() = Vector::Ones(n);
    int flags = 0;
    const long allocations = test::CountAllocations([&] {
      flags |= SUNLinSolInitialize(ls);
      flags |= SUNLinSolSetup(ls, f.A);
      flags |= SUNLinSolSolve(ls, f.A, f.x, f.b, 0.0);
      flags |= SUNLinSolSolve(ls, f.A, f.b, f.b, 0.0);  // x == b
    });
    EXPECT_EQ(flags, 0);
    EXPECT_EQ(allocations, 0) << n;
    SUNLinSolFree(ls);
  }
}

// ---- inside the integrators ---------------------------------------------------

// x' = A x with A = V D V^-1, eigenvalues -1, -1e2, -1e4, -1e6: stiff, fully
// coupled, x(t) = V exp(D t) V^-1 x0.
struct StiffLinear {
  StiffLinear() {
    const int n = 4;
    Matrix v(n, n);
    v << 1, 0.5, 0.2, 0.1,  //
        0.3, 1, 0.4, 0.2,   //
        -0.2, 0.1, 1, 0.5,  //
        0.1, -0.3, 0.2, 1;
    d = (Vector(n) << -1.0, -1e2, -1e4, -1e6).finished();
    vinv = v.inverse();
    this->v = v;
    a = v * d.asDiagonal() * vinv;
    x0 = (Vector(n) << 1.0, -0.5, 0.25, 2.0).finished();
  }
  Vector Exact(double t) const { return v * (d * t).array().exp().matrix().asDiagonal() * vinv * x0; }
  Matrix a, v, vinv;
  Vector d, x0;
};

int LinearRhs(realtype, N_Vector y, N_Vector ydot, void* user) {
  const Matrix& a = *static_cast<const Matrix*>(user);
  const auto n = a.rows();
  Eigen::Map<Vector>(N_VGetArrayPointer(ydot), n).noalias() = a * Eigen::Map<const Vector>(N_VGetArrayPointer(y), n);
  return 0;
}

struct DirectRun {
  long steps{0}, jacobians{0}, setups{-1};
  Vector x;
};

// CVODE BDF or ARKODE ESDIRK on x' = A x to tf, with SUNDIALS' dense solver
// or ours, called directly (no Simulator).
DirectRun Integrate(const StiffLinear& p, double tf, bool esdirk, bool eigen) {
  const int n = static_cast<int>(p.x0.size());
  Fixture f(n);
  Eigen::Map<Vector>(N_VGetArrayPointer(f.x), n) = p.x0;
  SUNLinearSolver ls = eigen ? NewEigenDenseLinearSolver(f.x, f.A, f.ctx) : SUNLinSol_Dense(f.x, f.A, f.ctx);
  void* user = const_cast<Matrix*>(&p.a);
  DirectRun r;
  double t = 0;
  if (!esdirk) {
    void* mem = CVodeCreate(CV_BDF, f.ctx);
    EXPECT_EQ(CVodeInit(mem, LinearRhs, 0.0, f.x), 0);
    CVodeSetUserData(mem, user);
    CVodeSStolerances(mem, 1e-10, 1e-12);
    EXPECT_EQ(CVodeSetLinearSolver(mem, ls, f.A), 0);
    CVodeSetMaxNumSteps(mem, 100000);
    EXPECT_EQ(CVode(mem, tf, f.x, &t, CV_NORMAL), CV_SUCCESS);
    CVodeGetNumSteps(mem, &r.steps);
    CVodeGetNumJacEvals(mem, &r.jacobians);
    CVodeFree(&mem);
  } else {
    void* mem = ARKStepCreate(nullptr, LinearRhs, 0.0, f.x, f.ctx);
    ARKStepSetUserData(mem, user);
    ARKStepSetTableNum(mem, ARKODE_ESDIRK547L2SA2_7_4_5, ARKODE_ERK_NONE);
    ARKStepSStolerances(mem, 1e-10, 1e-12);
    EXPECT_EQ(ARKStepSetLinearSolver(mem, ls, f.A), 0);
    ARKStepSetMaxNumSteps(mem, 100000);
    EXPECT_EQ(ARKStepEvolve(mem, tf, f.x, &t, ARK_NORMAL), ARK_SUCCESS);
    ARKStepGetNumSteps(mem, &r.steps);
    ARKStepGetNumJacEvals(mem, &r.jacobians);
    ARKStepFree(&mem);
  }
  r.setups = EigenDenseLinearSolverSetups(ls);
  r.x = f.xv();
  SUNLinSolFree(ls);
  return r;
}

TEST(EigenDenseSolver, CvodeAndArkodeGiveTheSameAnswerAsWithSundialsDense) {
  const StiffLinear p;
  const double tf = 2.0;
  const Vector exact = p.Exact(tf);
  for (bool esdirk : {false, true}) {
    const DirectRun ours = Integrate(p, tf, esdirk, true);
    const DirectRun theirs = Integrate(p, tf, esdirk, false);
    const char* method = esdirk ? "esdirk" : "bdf";
    EXPECT_GT(ours.setups, 0) << method << ": the Eigen solver factored";
    EXPECT_EQ(theirs.setups, -1);
    // The same factorization up to roundoff. The roundoff differences do
    // change a few step-size decisions (measured: BDF 1008 vs 1010 steps,
    // ESDIRK 511 vs 509), so the answers agree to the integration error,
    // not to the last bit: at rtol 1e-10 to 2e-11 (BDF) and 6e-10 (ESDIRK),
    // with errors against the closed form of 3.4e-10 vs 3.2e-10 and 6.6e-9
    // vs 6.0e-9.
    EXPECT_NEAR(static_cast<double>(ours.steps), static_cast<double>(theirs.steps), 0.01 * theirs.steps) << method;
    EXPECT_LT((ours.x - theirs.x).cwiseAbs().maxCoeff(), 2e-9) << method;
    const double e_ours = (ours.x - exact).cwiseAbs().maxCoeff();
    const double e_theirs = (theirs.x - exact).cwiseAbs().maxCoeff();
    EXPECT_LT(e_ours, 1e-8) << method << " vs closed form";
    EXPECT_LT(e_ours, 1.5 * e_theirs) << method << ": as accurate as with SUNLinSol_Dense";
  }
}

}  // namespace
}  // namespace blockwork::simtest
