#include <blockwork/blocks/nonlinear/switch.h>

#include <blockwork/blocks/block_checks.h>

#include <string>

namespace blockwork {

std::string to_string(SwitchCriterion criterion) {
  switch (criterion) {
    case SwitchCriterion::kGreaterOrEqual: return "u2 >= threshold";
    case SwitchCriterion::kGreater: return "u2 > threshold";
    case SwitchCriterion::kNotZero: return "u2 != 0";
  }
  return "unknown";
}

SwitchCriterion SwitchCriterionFromString(const std::string& criterion, const std::string& name) {
  for (SwitchCriterion c : {SwitchCriterion::kGreaterOrEqual, SwitchCriterion::kGreater, SwitchCriterion::kNotZero})
    if (criterion == to_string(c)) return c;
  block_checks::Throw("Switch", name, "criterion", "'" + criterion + "'",
                      "one of 'u2 >= threshold', 'u2 > threshold', 'u2 != 0'");
}

Switch::Switch(int size, std::string name, Options options)
    : LeafSystem(std::move(name)), criterion_(options.criterion), threshold_(options.threshold),
      zero_crossings_(options.zero_crossings) {
  const std::string kind = "Switch";
  block_checks::CheckSize(kind, this->name(), "size", size);
  if (options.control_size != 1 && options.control_size != size)
    block_checks::Throw(kind, this->name(), "control_size", std::to_string(options.control_size),
                        "1 or the size " + std::to_string(size));
  block_checks::CheckFinite(kind, this->name(), "threshold", threshold_);
  u0_ = DeclareInputPort("u0", size);
  control_ = DeclareInputPort("control", options.control_size);
  u1_ = DeclareInputPort("u1", size);
  y_ = DeclareVectorOutputPort("y", size, Feedthrough::On({u0_, control_, u1_}), &Switch::CalcY);
  if (!zero_crossings_) return;
  const double offset = criterion_ == SwitchCriterion::kNotZero ? 0.0 : threshold_;
  for (int j = 0; j < options.control_size; ++j) DeclareInputLevelWitness("control" + std::to_string(j), control_, j, offset);
}

void Switch::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u0 = context.input(u0_), control = context.input(control_), u1 = context.input(u1_);
  const bool scalar = control.size() == 1;
  for (int i = 0; i < y.size(); ++i) y(i) = Passes(control(scalar ? 0 : i)) ? u0(i) : u1(i);
}

}  // namespace blockwork
