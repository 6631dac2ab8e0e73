#include <blockwork/blocks/integrator.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Integrator::Integrator(int size, std::string name) : LeafSystem(std::move(name)), size_(size) {
  block_checks::CheckSize("Integrator", this->name(), "size", size_);
  Init(Vector::Zero(size_));
}

Integrator::Integrator(const Vector& initial_value, std::string name)
    : LeafSystem(std::move(name)), size_(static_cast<int>(initial_value.size())) {
  if (size_ == 0) {
    block_checks::Throw("Integrator", this->name(), "initial_value", "empty", "at least one entry");
  }
  Init(initial_value);
}

void Integrator::Init(const Vector& initial_value) {
  block_checks::CheckFinite("Integrator", name(), "initial_value", initial_value);
  DeclareContinuousState(initial_value);
  u_ = DeclareInputPort("u", size_);
  y_ = DeclareStateOutputPort("y", 0, size_);  // a view of the state: nothing computes or copies y
}

void Integrator::DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  derivatives = context.input(u_);
}

}  // namespace blockwork
