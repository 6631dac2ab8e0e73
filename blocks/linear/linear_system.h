// LinearSystem: a continuous or discrete linear state-space model (Drake's
// LinearSystem, Simulink's State-Space and Discrete State-Space).
//
//   input ports:  u (size m)
//   output ports: y (size p), Feedthrough::On({u}) when D has a non-zero
//                 entry, else Feedthrough::None (y reads the state only)
//   state:        continuous x (size n), default x0 (zeros), when period = 0;
//                 discrete [x[k]; x[k+1]] (size 2n), default [x0; x0], when
//                 period > 0; none when n = 0 (a pure gain y = D u)
//   parameters:   A (n x n), B (n x m), C (p x n), D (p x m), all finite and
//                 fixed; n >= 0, m >= 1, p >= 1 (m and p are D's columns and
//                 rows); period: 0 (continuous) or finite > 0 (discrete)
//   equations:    continuous:  dx/dt = A x + B u,  y = C x + D u
//                 discrete (t_k = k * period, k = 0, 1, ...):
//                   x[k+1] = A x[k] + B u(t_k),  x[0] = x0
//                   y(t) = C x[k] + D u(t)  for t in [t_k, t_{k+1})
//                 (y sampled at t_k is the difference equation's y[k]; see
//                 affine_system.h for the discrete state's two halves)
//   throws:       as AffineSystem: A not square, B, C, D or x0 of the wrong
//                 shape, D empty, a NaN or infinite entry, a bad period
//
// An AffineSystem with f0 = 0 and y0 = 0: both are internal::AffineSystemBase.
#pragma once

#include <blockwork/blocks/linear/affine_system.h>

#include <string>

namespace blockwork {

/// dx/dt = A x + B u (or x[k+1] = A x[k] + B u[k]), y = C x + D u (ports, state and equations above).
class LinearSystem final : public internal::AffineSystemBase {
 public:
  /// A continuous (period = 0) or discrete (period > 0) linear system
  /// starting at `x0` (empty: zeros). For n = 0 (a pure gain D) pass A as
  /// 0x0, B as 0 x m and C as p x 0. Throws blockwork::Error for the shapes
  /// and values listed in linear_system.h.
  LinearSystem(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double period = 0.0,
               std::string name = "linear_system", const Vector& x0 = Vector());
};

}  // namespace blockwork
