// DeadZone: zero output inside [lower, upper], the input minus the nearer
// limit outside (Simulink's Dead Zone).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   lower, upper (size n each, lower <= upper entrywise;
//                 -inf / +inf allowed for a one-sided zone)
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_lower" (g = u_i − lower_i) and "u<i>_upper"
//                 (g = u_i − upper_i), kBoth, one per finite limit, whose
//                 handlers do nothing: the solver lands where y's slope jumps
//   equation:     y_i = u_i − upper_i (u_i > upper_i), u_i − lower_i
//                 (u_i < lower_i), else 0
//   throws:       empty or mismatched limits, NaN, lower_i > upper_i
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = u − upper above the zone, u − lower below it, 0 inside (ports and equation above).
class DeadZone final : public LeafSystem {
 public:
  /// Limits per entry (n = lower.size()). Throws blockwork::Error for an
  /// empty `lower`, `upper` of another size, a NaN, or lower_i > upper_i.
  DeadZone(const Vector& lower, const Vector& upper, std::string name = "dead_zone", bool zero_crossings = true);
  /// The same scalar limits on each of `size` entries; throws as above and
  /// for size <= 0.
  DeadZone(double lower, double upper, int size, std::string name = "dead_zone", bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The lower edges of the zone (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper edges of the zone (+inf: none).
  const Vector& upper() const { return upper_; }
  /// Whether the block declares its witnesses on the edges.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector lower_, upper_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
