// Constant: a source whose output is a fixed vector.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None; a view of the parameter
//   state:        none
//   parameters:   "value" (numeric, size n; a sweep may change it in the context)
//   equation:     y = value
//   throws:       value empty or not finite
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = value: a constant vector source (ports and parameter above).
class Constant final : public LeafSystem {
 public:
  /// Outputs `value` (n = value.size()); throws blockwork::Error if it is
  /// empty or has a non-finite entry.
  explicit Constant(const Vector& value, std::string name = "constant");
  /// A scalar constant (n = 1); throws if `value` is not finite.
  explicit Constant(double value, std::string name = "constant");

  /// The output y, a view of the "value" parameter (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The "value" parameter, which a context may change (a sweep).
  ParameterIndex value_parameter() const { return value_; }
  /// The output size n.
  int size() const { return size_; }
  /// The value the block was built with (the "value" parameter of a default
  /// context; a context may hold another).
  const Vector& value() const { return default_numeric_parameter(value_); }

 private:
  int size_;
  ParameterIndex value_;
  OutputPortIndex y_;
};

}  // namespace blockwork
