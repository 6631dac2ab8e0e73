#include <blockwork/blocks/constant.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Constant::Constant(const Vector& value, std::string name)
    : LeafSystem(std::move(name)), size_(static_cast<int>(value.size())) {
  if (size_ == 0) block_checks::Throw("Constant", this->name(), "value", "empty", "at least one entry");
  block_checks::CheckFinite("Constant", this->name(), "value", value);
  value_ = DeclareNumericParameter("value", value);
  y_ = DeclareParameterOutputPort("y", value_);  // a view of the parameter: nothing to compute
}

Constant::Constant(double value, std::string name)
    : Constant(Vector::Constant(1, value), std::move(name)) {}

}  // namespace blockwork
