// Saturation: clamps each entry of the input between lower and upper limits.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   lower, upper (size n each, lower <= upper entrywise;
//                 -inf / +inf allowed for a one-sided limit)
//   equation:     y_i = min(max(u_i, lower_i), upper_i)
//   throws:       empty or mismatched limits, NaN, lower_i > upper_i
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

class Saturation final : public LeafSystem {
 public:
  Saturation(const Vector& lower, const Vector& upper, std::string name = "saturation");
  /// The same scalar limits on each of `size` entries.
  Saturation(double lower, double upper, int size, std::string name = "saturation");

  InputPortIndex u() const { return u_; }
  OutputPortIndex y() const { return y_; }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector lower_, upper_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
