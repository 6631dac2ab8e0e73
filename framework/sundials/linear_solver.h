// The Newton iteration's linear solver (CVODE BDF, ARKODE ESDIRK): its kind,
// with LinearSolverKind::kAuto resolved from the system's size and sparsity,
// the SUNDIALS matrix and solver, and for KLU the column-grouped
// finite-difference Jacobian. Internal.
#pragma once

#include <blockwork/framework/simulator_config.h>
#include <blockwork/framework/sundials/integrator.h>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <vector>

namespace blockwork::internal {

/// Nonzero pattern of the Jacobian by column: rows_of_col[j] lists, in
/// ascending order, the rows i with d f_i / d x_j != 0 (the diagonal always).
using SparsityPattern = std::vector<std::vector<int>>;

/// The pattern found by finite differences at (t, x0) and at a second,
/// deterministic point nearby (an entry that vanishes at one point, a
/// product with a zero state, is usually caught at the other): 2(n + 1)
/// evaluations of `problem`, counted into *rhs_evals. A failed evaluation
/// rethrows the problem's error.
SparsityPattern DetectSparsity(OdeProblem& problem, double t, const double* x0, int n, long* rhs_evals);

/// The upper and lower bandwidths of `pattern`.
void Bandwidths(const SparsityPattern& pattern, int* upper, int* lower);

/// A finite-difference Jacobian on a known pattern, for KLU: the columns are
/// grouped so that no two in a group share a row, and one evaluation of f
/// gives every column of a group.
class SparseJacobian {
 public:
  explicit SparseJacobian(const SparsityPattern& pattern);
  /// Number of structural nonzeros.
  long nonzeros() const { return static_cast<long>(rowidx_.size()); }
  /// Fills the CSC matrix J (created with nonzeros() entries) at (t, y),
  /// where fy = f(t, y); `ewt` are the integrator's error weights, `yp` and
  /// `fp` work vectors of n entries. Evaluations are counted into
  /// *rhs_evals. Returns 0, or the problem's failure.
  int Evaluate(OdeProblem& problem, double t, const double* y, const double* fy, const double* ewt, double* yp,
               double* fp, SUNMatrix J, long* rhs_evals);

 private:
  int n_;
  std::vector<long> colptr_, rowidx_;
  std::vector<std::vector<int>> groups_;
  std::vector<double> delta_;
};

/// A Newton linear solver and what it owns.
struct LinearSolver {
  LinearSolverKind kind{LinearSolverKind::kDense};  // never kAuto
  SUNMatrix A{nullptr};
  SUNLinearSolver LS{nullptr};
  std::unique_ptr<SparseJacobian> jacobian;  // kKlu only: the integrator installs it as its Jacobian function
  LinearSolver() = default;
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;
  ~LinearSolver();
};

/// Chooses config.linear_solver (kAuto: dense up to 30 states; else banded
/// if the band spans at most n/10 diagonals; else KLU when SUNDIALS has it;
/// else dense) and creates it for n-vectors like `y`, probing `problem` at
/// (t, y) for the sparsity when the choice needs it. Throws blockwork::Error
/// if SUNDIALS cannot create it.
std::unique_ptr<LinearSolver> CreateLinearSolver(const SimulatorConfig& config, OdeProblem& problem, double t,
                                                 N_Vector y, SUNContext sunctx, long* rhs_evals);

}  // namespace blockwork::internal
