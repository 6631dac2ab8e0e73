// Switch: passes u0 where the control input meets a criterion, else u1
// (Simulink's Switch; its three inputs in Simulink's order).
//
//   input ports:  u0 (size n), control (size 1, or n for a per-entry
//                 choice), u1 (size n)
//   output ports: y (size n), Feedthrough::On({u0, control, u1})
//   state:        none
//   parameters:   size n (> 0), control_size (1 or n), criterion
//                 ("u2 >= threshold", "u2 > threshold" or "u2 != 0"; u2 is
//                 the control, Simulink's second input), threshold (finite;
//                 unused by "u2 != 0");
//                 zero_crossings (fixed, default true): witnesses
//                 "control<j>" (g = control_j − threshold, or control_j for
//                 "u2 != 0"), kBoth, handlers that do nothing: the solver
//                 lands where y switches between its inputs
//   equation:     y_i = criterion(control_j) ? u0_i : u1_i, j = 0 for a
//                 scalar control, else j = i
//   throws:       size <= 0, control_size neither 1 nor n, a non-finite
//                 threshold, an unknown criterion (listing the valid ones)
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// When a Switch passes u0.
enum class SwitchCriterion {
  kGreaterOrEqual,  ///< "u2 >= threshold"
  kGreater,         ///< "u2 > threshold"
  kNotZero          ///< "u2 != 0"
};
/// "u2 >= threshold", "u2 > threshold", "u2 != 0".
std::string to_string(SwitchCriterion criterion);
/// The criterion named by to_string; another name throws blockwork::Error
/// naming the block `name` and listing the valid names.
SwitchCriterion SwitchCriterionFromString(const std::string& criterion, const std::string& name = "switch");

/// The fixed options of a Switch.
struct SwitchOptions {
  SwitchCriterion criterion{SwitchCriterion::kGreaterOrEqual};  ///< when u0 passes
  double threshold{0.0};       ///< compared with the control (not for kNotZero)
  int control_size{1};         ///< 1 (one choice for all entries) or n (per entry)
  bool zero_crossings{true};  ///< declare the witnesses on the control
};

/// y = u0 where the control meets the criterion, else u1 (ports and equation above).
class Switch final : public LeafSystem {
 public:
  /// The options type (SwitchOptions).
  using Options = SwitchOptions;

  /// Inputs and output of `size` entries. Throws blockwork::Error for a bad
  /// size, a control_size neither 1 nor `size`, or a non-finite threshold.
  explicit Switch(int size, std::string name = "switch", Options options = {});

  /// The input passed when the criterion holds (Simulink's first input).
  InputPortIndex u0() const { return u0_; }
  /// The control input (Simulink's second input, u2 in the criterion).
  InputPortIndex control() const { return control_; }
  /// The input passed otherwise (Simulink's third input).
  InputPortIndex u1() const { return u1_; }
  /// The output y (feeds through from all three inputs).
  OutputPortIndex y() const { return y_; }
  /// When u0 passes.
  SwitchCriterion criterion() const { return criterion_; }
  /// The threshold of the criterion.
  double threshold() const { return threshold_; }
  /// Whether the block declares its witnesses on the control.
  bool zero_crossings() const { return zero_crossings_; }
  /// The size of u0, u1 and y.
  int size() const { return get_input_port(u0_).size(); }
  /// The size of the control: 1 (one choice for all entries) or size().
  int control_size() const { return get_input_port(control_).size(); }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  bool Passes(double control) const {
    switch (criterion_) {
      case SwitchCriterion::kGreaterOrEqual: return control >= threshold_;
      case SwitchCriterion::kGreater: return control > threshold_;
      case SwitchCriterion::kNotZero: return control != 0.0;
    }
    return false;
  }

  SwitchCriterion criterion_;
  double threshold_;
  bool zero_crossings_;
  InputPortIndex u0_, control_, u1_;
  OutputPortIndex y_;
};

}  // namespace blockwork
