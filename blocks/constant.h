// Constant: a source whose output is a fixed vector.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None; a view of the parameter
//   state:        none
//   parameters:   "value" (numeric, size n; a sweep may change it in the context)
//   equation:     y = value
//   throws:       value empty or not finite
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

class Constant final : public LeafSystem {
 public:
  explicit Constant(const Vector& value, std::string name = "constant");
  /// A scalar constant (n = 1).
  explicit Constant(double value, std::string name = "constant");

  OutputPortIndex y() const { return y_; }
  ParameterIndex value_parameter() const { return value_; }
  int size() const { return size_; }

 private:
  int size_;
  ParameterIndex value_;
  OutputPortIndex y_;
};

}  // namespace blockwork
