// Integrator: vector integrator with an initial value.
//
//   input ports:  u (size n)
//   output ports: y (size n), a view of the state (no computation, no
//                 feedthrough)
//   state:        continuous x (size n), default x(t0) = initial_value
//   parameters:   initial_value (the default continuous state; change the
//                 context's continuous state to start elsewhere)
//   equations:    dx/dt = u,  y = x
//   throws:       size <= 0, non-finite initial value
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// dx/dt = u, y = x: a vector integrator (ports, state and equations above).
class Integrator final : public LeafSystem {
 public:
  /// Starts at zero. Throws blockwork::Error for size <= 0.
  explicit Integrator(int size, std::string name = "integrator");
  /// Starts at `initial_value` (its size is the block's size). Throws for an
  /// empty or non-finite initial value.
  explicit Integrator(const Vector& initial_value, std::string name = "integrator");

  /// The input u, the state's derivative (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, a view of the state (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The state size n.
  int size() const { return size_; }
  /// The default x(t0) the block was built with (size n).
  const Vector& initial_value() const { return default_continuous_state(); }

 private:
  void Init(const Vector& initial_value);
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  int size_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
