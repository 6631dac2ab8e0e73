#include <blockwork/framework/sundials/linear_solver.h>

#include <blockwork/framework/sundials/eigen_dense_solver.h>

#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#ifdef BLOCKWORK_HAVE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>

namespace blockwork::internal {

namespace {
// kAuto: dense up to this many states (docs/performance.md section 4).
constexpr int kAutoDenseMaxStates = 30;
#ifdef BLOCKWORK_HAVE_KLU
constexpr bool kHaveKlu = true;
#else
constexpr bool kHaveKlu = false;
#endif
}  // namespace

SparsityPattern DetectSparsity(OdeProblem& problem, double t, const double* x0, int n, long* rhs_evals) {
  std::vector<double> b(n), fb(n), p(n), fp(n);
  std::vector<std::vector<char>> nz(n, std::vector<char>(n, 0));
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < n; ++i)
      b[i] = x0[i] + (pass == 0 ? 0.0 : 1e-3 * (1.0 + std::abs(x0[i])) * (0.5 + 0.37 * ((i * 7) % 5)));
    ++*rhs_evals;
    if (problem.Derivatives(t, b.data(), fb.data(), true) != 0) problem.RethrowError();
    for (int j = 0; j < n; ++j) {
      std::copy(b.begin(), b.end(), p.begin());
      p[j] += 1e-4 * (1.0 + std::abs(b[j]));
      ++*rhs_evals;
      if (problem.Derivatives(t, p.data(), fp.data(), true) != 0) problem.RethrowError();
      for (int i = 0; i < n; ++i)
        if (!(fp[i] == fb[i])) nz[i][j] = 1;  // NaN counts as a dependency
    }
  }
  SparsityPattern rows_of_col(n);
  for (int j = 0; j < n; ++j) {
    nz[j][j] = 1;
    for (int i = 0; i < n; ++i)
      if (nz[i][j]) rows_of_col[j].push_back(i);
  }
  return rows_of_col;
}

void Bandwidths(const SparsityPattern& pattern, int* upper, int* lower) {
  *upper = *lower = 0;
  for (int j = 0; j < static_cast<int>(pattern.size()); ++j)
    for (int i : pattern[j]) {
      *upper = std::max(*upper, j - i);
      *lower = std::max(*lower, i - j);
    }
}

SparseJacobian::SparseJacobian(const SparsityPattern& pattern) : n_(static_cast<int>(pattern.size())) {
  colptr_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) {
    for (int i : pattern[j]) rowidx_.push_back(i);
    colptr_[j + 1] = static_cast<long>(rowidx_.size());
  }
  // Greedy column grouping: columns in one group share no row.
  std::vector<std::vector<char>> used;  // per group: rows touched
  for (int j = 0; j < n_; ++j) {
    std::size_t g = 0;
    for (; g < groups_.size(); ++g) {
      bool clash = false;
      for (int i : pattern[j]) clash = clash || used[g][i];
      if (!clash) break;
    }
    if (g == groups_.size()) {
      groups_.emplace_back();
      used.emplace_back(n_, 0);
    }
    groups_[g].push_back(j);
    for (int i : pattern[j]) used[g][i] = 1;
  }
  delta_.assign(n_, 0.0);
}

int SparseJacobian::Evaluate(OdeProblem& problem, double t, const double* y, const double* fy, const double* ewt,
                             double* yp, double* fp, SUNMatrix J, long* rhs_evals) {
#ifdef BLOCKWORK_HAVE_KLU
  std::copy(y, y + n_, yp);
  double* data = SUNSparseMatrix_Data(J);
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rowidx = SUNSparseMatrix_IndexValues(J);
  for (int j = 0; j <= n_; ++j) colptr[j] = static_cast<sunindextype>(colptr_[j]);
  for (std::size_t p = 0; p < rowidx_.size(); ++p) rowidx[p] = static_cast<sunindextype>(rowidx_[p]);
  const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
  for (const auto& group : groups_) {
    for (int j : group) {
      const double scale = ewt[j] > 0 ? 1.0 / ewt[j] : 1.0;
      delta_[j] = srur * std::max(std::abs(y[j]), scale);
      yp[j] = y[j] + delta_[j];
    }
    ++*rhs_evals;
    const int ret = problem.Derivatives(t, yp, fp, false);
    if (ret != 0) return ret;
    for (int j : group) {
      for (long p = colptr_[j]; p < colptr_[j + 1]; ++p) {
        const long i = rowidx_[p];
        data[p] = (fp[i] - fy[i]) / delta_[j];
      }
      yp[j] = y[j];
    }
  }
  return 0;
#else
  (void)problem; (void)t; (void)y; (void)fy; (void)ewt; (void)yp; (void)fp; (void)J; (void)rhs_evals;
  return -1;
#endif
}

LinearSolver::~LinearSolver() {
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
}

std::unique_ptr<LinearSolver> CreateLinearSolver(const SimulatorConfig& config, OdeProblem& problem, double t,
                                                 N_Vector y, SUNContext sunctx, long* rhs_evals) {
  const int n = static_cast<int>(N_VGetLength(y));
  const double* x0 = N_VGetArrayPointer(y);
  // The sparsity pattern, found by perturbation when needed (kAuto above
  // kAutoDenseMaxStates, kBanded without explicit bandwidths, kKlu), once.
  SparsityPattern rows;
  bool probed = false;
  auto probe = [&] {
    if (!probed) rows = DetectSparsity(problem, t, x0, n, rhs_evals);
    probed = true;
  };
  LinearSolverKind kind = config.linear_solver;
  if (kind == LinearSolverKind::kAuto) {
    kind = LinearSolverKind::kDense;
    if (n > kAutoDenseMaxStates) {
      probe();
      int mu = 0, ml = 0;
      Bandwidths(rows, &mu, &ml);
      // A narrow band: at most n/10 diagonals (= RHS evaluations per banded
      // difference-quotient Jacobian, against n for dense).
      if (10 * (mu + ml + 1) <= n) kind = LinearSolverKind::kBanded;
      else if (kHaveKlu) kind = LinearSolverKind::kKlu;
    }
  }
  auto solver = std::make_unique<LinearSolver>();
  switch (kind) {
    case LinearSolverKind::kAuto:  // resolved above
    case LinearSolverKind::kDense:
      kind = LinearSolverKind::kDense;
      solver->A = SUNDenseMatrix(n, n, sunctx);
      if (solver->A) UseEigenDenseMatrixOps(solver->A);  // I − γJ at each setup, and its clones
      if (solver->A) solver->LS = NewEigenDenseLinearSolver(y, solver->A, sunctx);
      break;
    case LinearSolverKind::kBanded: {
      const bool explicit_band = config.linear_solver == LinearSolverKind::kBanded;
      int mu = explicit_band ? config.band_upper : -1, ml = explicit_band ? config.band_lower : -1;
      if (mu < 0 || ml < 0) {
        probe();
        int dmu = 0, dml = 0;
        Bandwidths(rows, &dmu, &dml);
        if (mu < 0) mu = dmu;
        if (ml < 0) ml = dml;
      }
      mu = std::min(mu, n - 1);
      ml = std::min(ml, n - 1);
      solver->A = SUNBandMatrix(n, mu, ml, sunctx);
      if (solver->A) solver->LS = SUNLinSol_Band(y, solver->A, sunctx);
      break;
    }
    case LinearSolverKind::kKlu: {
#ifdef BLOCKWORK_HAVE_KLU
      probe();
      solver->jacobian = std::make_unique<SparseJacobian>(rows);
      solver->A = SUNSparseMatrix(n, n, static_cast<sunindextype>(solver->jacobian->nonzeros()), CSC_MAT, sunctx);
      if (solver->A) solver->LS = SUNLinSol_KLU(y, solver->A, sunctx);
#endif
      break;
    }
  }
  if (solver->A == nullptr || solver->LS == nullptr)
    throw Error("Simulator: creating the SUNDIALS linear solver (" + to_string(kind) + ") failed");
  solver->kind = kind;
  return solver;
}

}  // namespace blockwork::internal
