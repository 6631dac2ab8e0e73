// A SUNDIALS direct linear solver for dense matrices that factors and solves
// with Eigen (partial-pivoting LU), used by the Simulator for
// LinearSolverKind::kDense under CVODE BDF and ARKODE ESDIRK.
//
// Why: SUNDIALS' own dense solver (SUNLinSol_Dense: plain loops) is slow at
// the sizes the simulator sees (docs/performance.md, "What made the
// difference"). Eigen's LU is blocked and vectorized and gives the same factorization up to
// roundoff (same partial-pivoting rule: the largest entry of the column).
//
// It is a drop-in for SUNLinSol_Dense: type SUNLINEARSOLVER_DIRECT (so
// CVODE/ARKODE form I - gamma J themselves, with their own difference-quotient
// or user Jacobian, and scale the solution on a gamma change as for any
// direct solver), id SUNLINEARSOLVER_CUSTOM, on a SUNDenseMatrix (column-major
// data, SUNDenseMatrix_Data). Everything is allocated when it is created:
// setup and solve do not touch the heap.
//
//   setup(A):  LU of A (copied into the solver); an exactly zero (or
//              non-finite) pivot returns SUNLS_LUFACT_FAIL (> 0: recoverable,
//              the integrator retries with a smaller step), lastflag = that
//              pivot's column + 1, as SUNLinSol_Dense does.
//   solve(A, x, b): x = A^{-1} b with the last factorization (x may be b).
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace blockwork {

/// A new Eigen-backed dense direct linear solver for the n x n SUNDenseMatrix
/// `A` and vectors like `y` (a serial N_Vector of length n; used only for the
/// check). Returns nullptr if A is not a square SUNDenseMatrix or y does not
/// match. Free it with SUNLinSolFree.
SUNLinearSolver NewEigenDenseLinearSolver(N_Vector y, SUNMatrix A, SUNContext sunctx);

/// Replaces the copy, scale-add-identity and clone operations of the
/// SUNDenseMatrix `A` (and of its clones, e.g. CVODE's saved Jacobian) with
/// Eigen ones. CVODE forms I − γJ from the saved J at every linear-solver
/// setup through these two operations, which Debian's SUNDIALS implements
/// as slow element loops (docs/performance.md). Returns false (and changes
/// nothing) if A is not a SUNDenseMatrix.
bool UseEigenDenseMatrixOps(SUNMatrix A);

/// Setups (factorizations) and solves performed by a solver made by
/// NewEigenDenseLinearSolver since it was created (for tests); -1 for any other solver.
long EigenDenseLinearSolverSetups(SUNLinearSolver S);
long EigenDenseLinearSolverSolves(SUNLinearSolver S);

}  // namespace blockwork
