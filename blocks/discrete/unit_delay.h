// UnitDelay: delays a sampled input by one period (Simulink's Unit Delay,
// Drake's DiscreteTimeDelay with one step).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None (the output is the state,
//                 so a unit delay breaks algebraic loops)
//   state:        discrete, 2n entries: [held output (n), sample taken at
//                 the last tick (n)], both initial_value (zeros) at first
//   parameters:   period > 0, offset >= 0, initial_value (size n; fixed)
//   equations:    ticks t_k = offset + k*period, k = 0, 1, ...; at t_k:
//                   held <- sample,  sample <- u(t_k)
//                 y = held, so on [t_k, t_{k+1}) (at the tick itself too,
//                 once its events ran): y = u(t_{k-1}), with
//                 u(t_{-1}) = initial_value; before t_0: y = initial_value.
//                 Unlike a ZeroOrderHold (y = u(t_k) there), the sample just
//                 taken is shown one period later.
//                 Like every discrete update, the one at t_k reads u as it
//                 stands before that instant's updates: an input from another
//                 block updating at the same ticks (a ZOH, a second delay) is
//                 that block's previous value, so a chain adds one more
//                 period. For the z^-1 of a same-rate difference equation (a
//                 loop of discrete blocks) use ZeroOrderHold, which there is
//                 exactly x[k+1] = u[k].
//   throws:       size <= 0 or > limits::kMaxVectorSize, period <= 0 or
//                 not finite, offset < 0, an empty or non-finite initial value
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y(t) = u(t_{k-1}) on [t_k, t_{k+1}): a one-period delay (ports, state and equations above).
class UnitDelay final : public LeafSystem {
 public:
  /// Starts at zeros. Throws blockwork::Error for size <= 0 (or too large),
  /// period <= 0 or not finite, or offset < 0.
  UnitDelay(int size, double period, double offset = 0.0, std::string name = "unit_delay");
  /// Starts at `initial_value` (n = its size): the output until the second
  /// tick. Throws for an empty or non-finite initial value and as above.
  UnitDelay(const Vector& initial_value, double period, double offset = 0.0, std::string name = "unit_delay");

  /// The sampled input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the sample of the previous tick (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The sample period [s].
  double period() const { return period_; }
  /// The first tick [s].
  double offset() const { return offset_; }
  /// The vector size n.
  int size() const { return size_; }
  /// The output until the second tick (size n), as built.
  ConstVectorMap initial_value() const { return ConstVectorMap(default_discrete_state().data(), size_); }

 private:
  void Init(const Vector& initial_value);
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  double period_, offset_;
  int size_{0};
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
