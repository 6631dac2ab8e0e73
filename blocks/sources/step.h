// Step: a source that switches from one value to another at a given time.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None
//   state:        none
//   parameters:   initial_value, final_value (size n each, finite),
//                 step_time (finite; any sign)
//   equation:     y = initial_value for t < step_time,
//                 y = final_value   for t >= step_time (right-continuous)
//   events:       step_time is a time breakpoint: the simulator stops there
//                 and restarts the integrator
//   throws:       empty or mismatched values, non-finite entries or step_time
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = initial_value before step_time, final_value from step_time on (ports above).
class Step final : public LeafSystem {
 public:
  /// Per-entry values (n = initial_value.size()). Throws blockwork::Error for
  /// an empty `initial_value`, `final_value` of another size, a non-finite
  /// entry or a non-finite step_time.
  Step(double step_time, const Vector& initial_value, const Vector& final_value, std::string name = "step");
  /// The same scalar values on each of `size` entries (Simulink's defaults:
  /// step_time 1, 0 -> 1); throws as above and for size <= 0.
  explicit Step(double step_time = 1.0, double initial_value = 0.0, double final_value = 1.0, int size = 1,
                std::string name = "step");

  /// The output y (no inputs).
  OutputPortIndex y() const { return y_; }
  /// The output size n.
  int size() const { return static_cast<int>(initial_value_.size()); }
  /// The switching time [s].
  double step_time() const { return step_time_; }
  /// The output before step_time.
  const Vector& initial_value() const { return initial_value_; }
  /// The output from step_time on.
  const Vector& final_value() const { return final_value_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  double step_time_;
  Vector initial_value_, final_value_;
  OutputPortIndex y_;
};

}  // namespace blockwork
