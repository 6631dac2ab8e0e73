// FirstOrderLag: a vector of first-order low-pass filters, 1/(tau s + 1).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None (the output is the state)
//   state:        continuous x (size n), default initial_value (zeros)
//   parameters:   "tau" (numeric, size n, > 0; a sweep may change it),
//                 start_at_rest (fixed): if set, an initialization event
//                 sets x(t0) = u(t0), so the filter starts at rest on its
//                 input instead of at initial_value
//   equations:    dx/dt = (u - x) / tau  (entrywise),  y = x
//   throws:       size <= 0, tau <= 0 or not finite, initial value of the
//                 wrong size
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

struct FirstOrderLagOptions {
  Vector initial_value;       // empty: zeros
  bool start_at_rest{false};  // x(t0) = u(t0) (initialization event)
};

class FirstOrderLag final : public LeafSystem {
 public:
  using Options = FirstOrderLagOptions;

  FirstOrderLag(const Vector& tau, std::string name = "lag", Options options = {});
  /// The same tau on each of `size` entries.
  FirstOrderLag(double tau, int size, std::string name = "lag", Options options = {});

  InputPortIndex u() const { return u_; }
  OutputPortIndex y() const { return y_; }
  ParameterIndex tau_parameter() const { return tau_; }
  int size() const { return size_; }
  bool start_at_rest() const { return start_at_rest_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  int size_;
  bool start_at_rest_;
  ParameterIndex tau_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
