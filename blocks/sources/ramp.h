// Ramp: a source that starts rising (or falling) linearly at a given time.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None
//   state:        none
//   parameters:   slope, initial_output (size n each, finite),
//                 start_time (finite; any sign)
//   equation:     y = initial_output + slope * max(0, t - start_time)
//   events:       start_time (the slope's corner) is a time breakpoint: the
//                 simulator stops there and restarts the integrator
//   throws:       empty or mismatched vectors, non-finite entries or start_time
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = initial_output + slope * max(0, t - start_time) (ports above).
class Ramp final : public LeafSystem {
 public:
  /// Per-entry slope and initial output (n = slope.size()). Throws
  /// blockwork::Error for an empty `slope`, `initial_output` of another
  /// size, a non-finite entry or a non-finite start_time.
  Ramp(const Vector& slope, double start_time, const Vector& initial_output, std::string name = "ramp");
  /// The same scalars on each of `size` entries (Simulink's defaults: slope
  /// 1 from t = 0, starting at 0); throws as above and for size <= 0.
  explicit Ramp(double slope = 1.0, double start_time = 0.0, double initial_output = 0.0, int size = 1,
                std::string name = "ramp");

  /// The output y (no inputs).
  OutputPortIndex y() const { return y_; }
  /// The output size n.
  int size() const { return static_cast<int>(slope_.size()); }
  /// The slope dy/dt after start_time [1/s].
  const Vector& slope() const { return slope_; }
  /// The time the ramp starts [s].
  double start_time() const { return start_time_; }
  /// The output up to start_time.
  const Vector& initial_output() const { return initial_output_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector slope_;
  double start_time_;
  Vector initial_output_;
  OutputPortIndex y_;
};

}  // namespace blockwork
