// Saturation: clamps each entry of the input between lower and upper limits.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   lower, upper (size n each, lower <= upper entrywise;
//                 -inf / +inf allowed for a one-sided limit)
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
  Saturation(const Vector& lower, const Vector& upper, std::string name = "saturation");
  /// The same scalar limits on each of `size` entries; throws as above and
  /// for size <= 0.
  Saturation(double lower, double upper, int size, std::string name = "saturation");

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, u clamped (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The lower limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper limits (+inf: none).
  const Vector& upper() const { return upper_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector lower_, upper_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
