// ZeroOrderHold: samples its input periodically and holds it.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None (the output is the state,
//                 so a ZOH breaks algebraic loops)
//   state:        discrete x (size n), default initial_value (zeros): the
//                 output before the first sample when offset > 0
//   parameters:   period > 0, offset >= 0 (fixed)
//   equations:    at t_k = offset + k*period, k = 0, 1, ...:  x <- u(t_k)
//                 y = x
//   throws:       size <= 0, period <= 0, offset < 0, initial value of the
//                 wrong size
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// Samples u at t_k = offset + k*period and holds it (ports, state and equations above).
class ZeroOrderHold final : public LeafSystem {
 public:
  /// Holds zeros before the first sample. Throws blockwork::Error for
  /// size <= 0, period <= 0 or not finite, or offset < 0.
  ZeroOrderHold(int size, double period, double offset = 0.0, std::string name = "zoh");
  /// Holds `initial_value` before the first sample (n = its size). Throws for
  /// an empty or non-finite initial value and as above.
  ZeroOrderHold(const Vector& initial_value, double period, double offset = 0.0,
                std::string name = "zoh");

  /// The sampled input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the held sample (no feedthrough: breaks algebraic loops).
  OutputPortIndex y() const { return y_; }
  /// The sample period [s].
  double period() const { return period_; }
  /// The first sample time [s].
  double offset() const { return offset_; }
  /// The output before the first sample (size n), as built.
  const Vector& initial_value() const { return default_discrete_state(); }

 private:
  void Init(const Vector& initial_value);
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  double period_, offset_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
