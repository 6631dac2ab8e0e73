// Linear analysis of a system about an operating point: Linearize (A, B, C,
// D by central differences), Eigenvalues, and FrequencyResponse.
//
//   auto context = diagram->CreateDefaultContext();
//   context->FixInputPortValue(InputPortIndex(0), u0);
//   const Linearization lin = Linearize(*diagram, *context);
//   const Eigen::VectorXcd poles = Eigenvalues(lin.A);
//   const FrequencyResponseData bode = FrequencyResponse(lin, omega);
//
// What is linearized (docs/analysis.md gives the step rule and its error):
// - continuous states present: dx/dt = A x + B u, y = C x + D u about the
//   context's time, state and inputs; discrete states are held at their
//   values in the context (A covers the continuous states only);
// - no continuous state and periodic discrete updates of one period T:
//   x[k+1] = A x[k] + B u[k], y = C x + D u (Linearization::period = T);
// - neither: A, B, C empty and D the static gain.
// u stacks the listed input ports, y the listed output ports, in the order
// given; inputs must have values in the context (fixed, or for a subsystem,
// connected). The context is not changed.
//
// The result carries warnings and nothing is printed: a leaf is flagged when
// one of its witness functions changes sign (or is zero) within the
// difference step about the operating point, i.e. the point sits on a switch
// (a sign, a saturation at its corner) and the slopes mix both sides; and a
// state or input is flagged when its slopes change as the step is cut (a
// boundary layer narrower than the step, see LinearizeOptions).
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <Eigen/Dense>

#include <limits>
#include <string>
#include <vector>

namespace blockwork {

/// How Linearize differentiates.
struct LinearizeOptions {
  /// Central differences with step h_j = relative_step * max(1, |z_j|) for
  /// each state or input entry z_j (rounded so z_j ± h_j is exact). The
  /// default, the cube root of the machine epsilon (6.1e-6), balances the
  /// O(h^2) truncation against rounding (docs/analysis.md). Must be finite and > 0.
  double relative_step = std::cbrt(std::numeric_limits<double>::epsilon());
  /// Each column is also differenced with h/8; where the two disagree (by
  /// more than step_check_tolerance relative, beyond rounding) the step is
  /// cut to h/8 and checked again, at most this many times, and a warning
  /// says so: a boundary layer narrower than the step (a sliding-mode
  /// controller's sat(s/phi)) would otherwise give a secant across its
  /// corner. -1: no check (one central difference per column).
  int max_step_reductions = 6;
  /// Relative agreement of the h and h/8 slopes that accepts a column.
  double step_check_tolerance = 1e-3;
};

/// One thing Linearize noticed about the operating point.
struct LinearizationWarning {
  std::string block_path;  ///< the leaf's path, such as "controller/sat"
  std::string port;        ///< the input port(s) its witness reads, comma-separated; empty if not declared
  std::string reason;      ///< what and why, in words
};

/// The matrices of a linearization and what was noticed.
struct Linearization {
  Matrix A;  ///< n x n: state to state derivative (continuous) or next state (discrete)
  Matrix B;  ///< n x m: stacked listed inputs to the same
  Matrix C;  ///< p x n: state to the stacked listed outputs
  Matrix D;  ///< p x m: inputs to outputs
  /// 0 for a continuous linearization, else the discrete update period T.
  double period{0.0};
  /// "<block path>.<state name>" of each state entry (row of A), such as "plant/arm.q0".
  std::vector<std::string> state_names;
  /// Witness functions at a switch (see the file comment); empty when none.
  std::vector<LinearizationWarning> warnings;
  /// True for x[k+1] = A x[k] + B u[k].
  bool is_discrete() const { return period > 0.0; }
};

/// Linearizes `system` about `context` (see the file comment) for the input
/// ports `inputs` and output ports `outputs` of `system`. Throws
/// blockwork::Error for a context of another system, a bad or repeated port
/// index, a listed input without a value, a non-finite operating point,
/// discrete updates of different periods in a purely discrete system, bad
/// options, or a non-finite derivative or output (naming the row and column).
Linearization Linearize(const System& system, const Context& context, const std::vector<InputPortIndex>& inputs,
                        const std::vector<OutputPortIndex>& outputs, const LinearizeOptions& options = {});
/// Linearize for every input port and every output port of `system`.
Linearization Linearize(const System& system, const Context& context, const LinearizeOptions& options = {});

/// "<block path>.<state name>" of each continuous state entry of `system`, in
/// the order of the context's continuous state (Linearization::state_names).
std::vector<std::string> ContinuousStateNames(const System& system);
/// "<block path>.xd<i>" of each discrete state entry of `system`, in the
/// order of the context's discrete state.
std::vector<std::string> DiscreteStateNames(const System& system);

/// The eigenvalues of the square matrix `A`, ordered by decreasing real part
/// (then decreasing imaginary part). Throws blockwork::Error if `A` is not
/// square or has a non-finite entry.
Eigen::VectorXcd Eigenvalues(const Matrix& A);

/// Eigenvalues and eigenvectors of a square matrix.
struct EigenPairs {
  Eigen::VectorXcd values;   ///< in Eigenvalues' order
  Eigen::MatrixXcd vectors;  ///< column k belongs to values[k]
};
/// Eigenvalues(A) with their eigenvectors; throws as Eigenvalues.
EigenPairs EigenDecomposition(const Matrix& A);

/// G(jw) at each frequency of a linear system.
struct FrequencyResponseData {
  Vector omega;                             ///< frequencies [rad/s], as given
  std::vector<Eigen::MatrixXcd> response;   ///< G at omega[k]: p x m complex
  /// |G_ij| at each frequency.
  Vector Magnitude(int output, int input) const;
  /// arg G_ij [rad] at each frequency, unwrapped along omega (no jumps of more than pi).
  Vector Phase(int output, int input) const;
};

/// G = C (sI - A)^-1 B + D at s = j*omega[k] (period 0), or at z =
/// exp(j*omega[k]*period) for a discrete system. Throws blockwork::Error for
/// inconsistent shapes, a negative or non-finite frequency, or a frequency
/// at which sI - A (zI - A) is singular (a pole on the axis).
FrequencyResponseData FrequencyResponse(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                                        const Vector& omega, double period = 0.0);
/// FrequencyResponse of a linearization (its period decides s or z).
FrequencyResponseData FrequencyResponse(const Linearization& linearization, const Vector& omega);

}  // namespace blockwork
