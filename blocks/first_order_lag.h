// FirstOrderLag: a vector of first-order low-pass filters, 1/(tau s + 1).
//
//   input ports:  u (size n)
//   output ports: y (size n), a view of the state (no computation, no
//                 feedthrough)
//   state:        continuous x (size n), default initial_value (zeros)
//   parameters:   "tau" (numeric, size n, > 0; a sweep may change it),
//                 start_at_rest (fixed): if set, an initialization event
//                 sets x(t0) = u(t0), so the filter starts at rest on its
//                 input instead of at initial_value
//   equations:    dx/dt = (u - x) / tau  (entrywise),  y = x
//   throws:       size <= 0, tau <= 0 or not finite, initial value of the
//                 wrong size
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The fixed options of a FirstOrderLag.
struct FirstOrderLagOptions {
  Vector initial_value;       ///< the default x(t0), size n; empty: zeros
  bool start_at_rest{false};  ///< x(t0) = u(t0) (initialization event)
};

/// y = x, dx/dt = (u - x) / tau: first-order low-pass filters (ports and equations above).
class FirstOrderLag final : public LeafSystem {
 public:
  /// The options type (FirstOrderLagOptions).
  using Options = FirstOrderLagOptions;

  /// One filter per entry of `tau` (n = tau.size()). Throws blockwork::Error
  /// for an empty `tau`, an entry <= 0 or not finite, or an initial value
  /// that is not finite or not of size n.
  FirstOrderLag(const Vector& tau, std::string name = "lag", Options options = {});
  /// The same tau on each of `size` entries; throws as above and for size <= 0.
  FirstOrderLag(double tau, int size, std::string name = "lag", Options options = {});

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the state (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The "tau" parameter, which a context may change (a sweep).
  ParameterIndex tau_parameter() const { return tau_; }
  /// The number of filters n.
  int size() const { return size_; }
  /// Whether an initialization event sets x(t0) = u(t0).
  bool start_at_rest() const { return start_at_rest_; }
  /// The time constants the block was built with (the "tau" parameter of a
  /// default context; a context may hold others).
  const Vector& tau() const { return default_numeric_parameter(tau_); }
  /// The default x(t0) (size n), as built.
  const Vector& initial_value() const { return default_continuous_state(); }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  int size_;
  bool start_at_rest_;
  ParameterIndex tau_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
