// Saturation: clamps each entry of the input between lower and upper limits.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   lower, upper (size n each, lower <= upper entrywise;
//                 -inf / +inf allowed for a one-sided limit)
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_lower" (g = u_i − lower_i) and "u<i>_upper"
//                 (g = u_i − upper_i), kBoth, one per finite limit, whose
//                 handlers do nothing: the variable-step solver lands on
//                 each time an entry reaches or leaves a limit (where y's
//                 slope jumps). They add steps there only; y is the same.
//   equation:     y_i = min(max(u_i, lower_i), upper_i)
//   throws:       empty or mismatched limits, NaN, lower_i > upper_i
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y_i = min(max(u_i, lower_i), upper_i): clamps each entry (ports and equation above).
class Saturation final : public LeafSystem {
 public:
  /// Limits per entry (n = lower.size()). Throws blockwork::Error for an
  /// empty `lower`, `upper` of another size, a NaN, or lower_i > upper_i.
  /// `zero_crossings`: declare the witnesses on the finite limits.
  Saturation(const Vector& lower, const Vector& upper, std::string name = "saturation",
             bool zero_crossings = true);
  /// The same scalar limits on each of `size` entries; throws as above and
  /// for size <= 0.
  Saturation(double lower, double upper, int size, std::string name = "saturation", bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, u clamped (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The lower limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper limits (+inf: none).
  const Vector& upper() const { return upper_; }
  /// Whether the block declares its witnesses on the limits.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector lower_, upper_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
