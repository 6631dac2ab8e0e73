#include <blockwork/blocks/sources/step.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Step::Step(double step_time, const Vector& initial_value, const Vector& final_value, std::string name)
    : LeafSystem(std::move(name)), step_time_(step_time), initial_value_(initial_value), final_value_(final_value) {
  const std::string kind = "Step";
  if (initial_value_.size() == 0)
    block_checks::Throw(kind, this->name(), "initial_value", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "initial_value", static_cast<int>(initial_value_.size()));
  const int n = size();
  block_checks::CheckVectorSize(kind, this->name(), "final_value", final_value_, n);
  block_checks::CheckFinite(kind, this->name(), "initial_value", initial_value_);
  block_checks::CheckFinite(kind, this->name(), "final_value", final_value_);
  block_checks::CheckFinite(kind, this->name(), "step_time", step_time_);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &Step::CalcY);
  DeclareTimeBreakpoints({step_time_});
}

Step::Step(double step_time, double initial_value, double final_value, int size, std::string name)
    : Step(step_time, block_checks::Repeated("Step", name, initial_value, size),
           block_checks::Repeated("Step", name, final_value, size), name) {}

void Step::CalcY(const Context& context, VectorRef y) const {
  y = context.time() < step_time_ ? initial_value_ : final_value_;
}

}  // namespace blockwork
