// AffineSystem: a continuous or discrete state-space model with constant
// terms (Drake's AffineSystem).
//
//   input ports:  u (size m)
//   output ports: y (size p), Feedthrough::On({u}) when D has a non-zero
//                 entry, else Feedthrough::None (y reads the state only)
//   state:        continuous x (size n), default x0 (zeros), when period = 0;
//                 discrete [x[k]; x[k+1]] (size 2n), default [x0; x0], when
//                 period > 0; none when n = 0 (a static map y = D u + y0)
//   parameters:   A (n x n), B (n x m), f0 (size n), C (p x n), D (p x m),
//                 y0 (size p), all finite and fixed; n >= 0, m >= 1, p >= 1
//                 (m and p are D's columns and rows: ports are never empty);
//                 period: 0 (continuous) or finite > 0 (discrete)
//   equations:    continuous:  dx/dt = A x + B u + f0,  y = C x + D u + y0
//                 discrete (t_k = k * period, k = 0, 1, ...):
//                   x[k+1] = A x[k] + B u(t_k) + f0,  x[0] = x0
//                   y(t) = C x[k] + D u(t) + y0  for t in [t_k, t_{k+1})
//                 so y sampled at t_k is exactly the difference equation's
//                 y[k] = C x[k] + D u[k] + y0 (Simulink's discrete
//                 state-space). The update at t_k shifts x[k+1] into the
//                 first half of the state and computes the next x[k+2]
//                 from u(t_k) into the second half.
//   throws:       A not square, B, C, D or f0, y0, x0 of the wrong shape,
//                 D empty, a NaN or infinite entry, a sample period that is
//                 negative or not finite, n, m or p > limits::kMaxVectorSize
//
// LinearSystem (linear_system.h) and TransferFunction (transfer_function.h)
// are the same block with f0 = 0, y0 = 0: all three share
// internal::AffineSystemBase, which holds the one implementation.
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The matrices of an affine state-space model (see affine_system.h).
struct AffineMatrices {
  Matrix A;   ///< n x n
  Matrix B;   ///< n x m
  Vector f0;  ///< size n (empty: zeros)
  Matrix C;   ///< p x n
  Matrix D;   ///< p x m (m, p >= 1)
  Vector y0;  ///< size p (empty: zeros)
};

namespace internal {

/// The one implementation of AffineSystem, LinearSystem and TransferFunction:
/// checks the matrices, declares the ports and state, and evaluates the
/// equations of affine_system.h.
class AffineSystemBase : public LeafSystem {
 public:
  /// The input u (size m).
  InputPortIndex u() const { return u_; }
  /// The output y (size p); feeds through from u only when D is non-zero.
  OutputPortIndex y() const { return y_; }
  /// The state matrix A (n x n).
  const Matrix& A() const { return A_; }
  /// The input matrix B (n x m).
  const Matrix& B() const { return B_; }
  /// The output matrix C (p x n).
  const Matrix& C() const { return C_; }
  /// The feedthrough matrix D (p x m).
  const Matrix& D() const { return D_; }
  /// The constant term of the state equation f0 (size n; zeros for a LinearSystem).
  const Vector& f0() const { return f0_; }
  /// The constant term of the output y0 (size p; zeros for a LinearSystem).
  const Vector& y0() const { return y0_; }
  /// The initial state x0 (size n).
  const Vector& x0() const { return x0_; }
  /// The sample period [s]; 0 for a continuous system.
  double period() const { return period_; }
  /// Whether the system is discrete (period > 0).
  bool is_discrete() const { return period_ > 0.0; }
  /// The number of states n (rows of A).
  int state_size() const { return static_cast<int>(A_.rows()); }
  /// Whether y reads u directly (D has a non-zero entry).
  bool has_feedthrough() const { return feedthrough_; }

 protected:
  /// Checks `m` (errors start "<kind> '<name>'") and declares everything.
  /// `x0` empty means zeros.
  AffineSystemBase(const std::string& kind, AffineMatrices m, double period, std::string name, const Vector& x0);

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;
  void Update(const Context& context, VectorRef next) const;

  Matrix A_, B_, C_, D_;
  Vector f0_, y0_, x0_;
  double period_;
  bool feedthrough_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace internal

/// dx/dt = A x + B u + f0 (or x[k+1] = A x[k] + B u[k] + f0), y = C x + D u + y0
/// (ports, state and equations above).
class AffineSystem final : public internal::AffineSystemBase {
 public:
  /// A continuous (period = 0) or discrete (period > 0) affine system
  /// starting at `x0`; an empty `f0`, `y0` or `x0` means zeros. Throws blockwork::Error for the
  /// shapes and values listed in affine_system.h.
  AffineSystem(const Matrix& A, const Matrix& B, const Vector& f0, const Matrix& C, const Matrix& D,
               const Vector& y0, double period = 0.0, std::string name = "affine_system",
               const Vector& x0 = Vector());
};

}  // namespace blockwork
