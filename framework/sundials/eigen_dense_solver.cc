// Eigen-backed SUNDIALS dense direct linear solver (see the header).
#include <blockwork/framework/sundials/eigen_dense_solver.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

namespace blockwork {

namespace {

// The solver's content: the factorization and a copy of b for x == b, all
// sized for n at creation.
struct EigenDenseContent {
  explicit EigenDenseContent(sunindextype size) : n(size), lu(size), rhs(size) {}
  sunindextype n;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd rhs;
  bool factored{false};
  sunindextype last_flag{SUNLS_SUCCESS};
  long setups{0};
  long solves{0};
};

EigenDenseContent& Content(SUNLinearSolver S) { return *static_cast<EigenDenseContent*>(S->content); }

bool IsSquareDense(SUNMatrix A, sunindextype n) {
  return A != nullptr && SUNMatGetID(A) == SUNMATRIX_DENSE && SUNDenseMatrix_Rows(A) == n &&
         SUNDenseMatrix_Columns(A) == n;
}

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int Initialize(SUNLinearSolver S) {
  if (S == nullptr || S->content == nullptr) return SUNLS_MEM_NULL;
  Content(S).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Setup(SUNLinearSolver S, SUNMatrix A) {
  if (S == nullptr || S->content == nullptr) return SUNLS_MEM_NULL;
  EigenDenseContent& c = Content(S);
  c.factored = false;
  if (!IsSquareDense(A, c.n)) return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  const Eigen::Index n = static_cast<Eigen::Index>(c.n);
  c.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), n, n));  // in place: no allocation
  ++c.setups;
  // Eigen does not stop at a zero pivot (it leaves the column and goes on);
  // SUNDIALS' dense LU does, and reports it as a recoverable failure.
  const auto& lu = c.lu.matrixLU();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double pivot = lu(k, k);
    if (pivot == 0.0 || !std::isfinite(pivot)) {
      c.last_flag = static_cast<sunindextype>(k + 1);
      return SUNLS_LUFACT_FAIL;
    }
  }
  c.factored = true;
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype /*tol: direct*/) {
  if (S == nullptr || S->content == nullptr || x == nullptr || b == nullptr) return SUNLS_MEM_NULL;
  EigenDenseContent& c = Content(S);
  if (!c.factored || (A != nullptr && !IsSquareDense(A, c.n)) || N_VGetLength(x) != c.n ||
      N_VGetLength(b) != c.n)
    return static_cast<int>(c.last_flag = SUNLS_ILL_INPUT);
  const Eigen::Index n = static_cast<Eigen::Index>(c.n);
  double* xd = N_VGetArrayPointer(x);
  const double* bd = N_VGetArrayPointer(b);
  if (xd == nullptr || bd == nullptr) return static_cast<int>(c.last_flag = SUNLS_MEM_FAIL);
  Eigen::Map<Eigen::VectorXd> xv(xd, n);
  // x = P b, then the two triangular solves in place (what
  // PartialPivLU::solve does, without its temporaries and safe for x == b).
  if (xd == bd) {
    c.rhs = xv;
    xv.noalias() = c.lu.permutationP() * c.rhs;
  } else {
    xv.noalias() = c.lu.permutationP() * Eigen::Map<const Eigen::VectorXd>(bd, n);
  }
  c.lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(xv);
  c.lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace(xv);
  ++c.solves;
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype LastFlag(SUNLinearSolver S) {
  return (S == nullptr || S->content == nullptr) ? SUNLS_MEM_NULL : Content(S).last_flag;
}

int Space(SUNLinearSolver S, long* lenrw, long* leniw) {
  if (S == nullptr || S->content == nullptr || lenrw == nullptr || leniw == nullptr) return SUNLS_MEM_NULL;
  const long n = static_cast<long>(Content(S).n);
  *lenrw = n * n + n;  // the LU and the copy of b
  *leniw = 2 * n + 4;  // permutation, transpositions, flags
  return SUNLS_SUCCESS;
}

int Free(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  delete static_cast<EigenDenseContent*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

// ---- matrix operations ------------------------------------------------------

using DenseMap = Eigen::Map<Eigen::MatrixXd>;
DenseMap AsEigen(SUNMatrix A) {
  return DenseMap(SUNDenseMatrix_Data(A), SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A));
}
bool SameShapeDense(SUNMatrix A, SUNMatrix B) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNMatGetID(B) == SUNMATRIX_DENSE &&
         SUNDenseMatrix_Rows(A) == SUNDenseMatrix_Rows(B) && SUNDenseMatrix_Columns(A) == SUNDenseMatrix_Columns(B);
}
int EigenCopy(SUNMatrix A, SUNMatrix B) {  // B = A
  if (!SameShapeDense(A, B)) return SUNMAT_ILL_INPUT;
  AsEigen(B) = AsEigen(A);
  return SUNMAT_SUCCESS;
}
int EigenScaleAddI(realtype c, SUNMatrix A) {  // A = c A + I
  DenseMap M = AsEigen(A);
  M *= c;
  M.diagonal().array() += 1.0;
  return SUNMAT_SUCCESS;
}
SUNMatrix EigenClone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A), A->sunctx);
  if (B != nullptr) UseEigenDenseMatrixOps(B);
  return B;
}

}  // namespace

bool UseEigenDenseMatrixOps(SUNMatrix A) {
  if (A == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE) return false;
  A->ops->copy = EigenCopy;
  A->ops->scaleaddi = EigenScaleAddI;
  A->ops->clone = EigenClone;
  return true;
}

SUNLinearSolver NewEigenDenseLinearSolver(N_Vector y, SUNMatrix A, SUNContext sunctx) {
  if (A == nullptr || y == nullptr || SUNMatGetID(A) != SUNMATRIX_DENSE) return nullptr;
  const sunindextype n = SUNDenseMatrix_Rows(A);
  if (SUNDenseMatrix_Columns(A) != n || n <= 0) return nullptr;
  const N_Vector_ID vid = N_VGetVectorID(y);
  if (vid != SUNDIALS_NVEC_SERIAL && vid != SUNDIALS_NVEC_OPENMP && vid != SUNDIALS_NVEC_PTHREADS)
    return nullptr;  // the data must be one contiguous array
  if (N_VGetLength(y) != n) return nullptr;

  SUNLinearSolver S = SUNLinSolNewEmpty(sunctx);
  if (S == nullptr) return nullptr;
  S->ops->gettype = GetType;
  S->ops->getid = GetId;
  S->ops->initialize = Initialize;
  S->ops->setup = Setup;
  S->ops->solve = Solve;
  S->ops->lastflag = LastFlag;
  S->ops->space = Space;
  S->ops->free = Free;
  try {
    S->content = new EigenDenseContent(n);
  } catch (...) {  // std::bad_alloc: report as SUNDIALS does, by a null solver
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  return S;
}

long EigenDenseLinearSolverSetups(SUNLinearSolver S) {
  if (S == nullptr || S->ops == nullptr || S->ops->setup != Setup || S->content == nullptr) return -1;
  return Content(S).setups;
}

long EigenDenseLinearSolverSolves(SUNLinearSolver S) {
  if (S == nullptr || S->ops == nullptr || S->ops->setup != Setup || S->content == nullptr) return -1;
  return Content(S).solves;
}

}  // namespace blockwork
