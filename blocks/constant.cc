#include "blocks/constant.h"

#include "blocks/block_checks.h"

namespace blockwork {

Constant::Constant(const Vector& value, std::string name)
    : LeafSystem(std::move(name)), size_(static_cast<int>(value.size())) {
  if (size_ == 0) block_checks::Throw("Constant", this->name(), "value", "empty", "at least one entry");
  block_checks::CheckFinite("Constant", this->name(), "value", value);
  value_ = DeclareNumericParameter("value", value);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &Constant::CalcY);
}

Constant::Constant(double value, std::string name)
    : Constant(Vector::Constant(1, value), std::move(name)) {}

void Constant::CalcY(const Context& context, VectorRef y) const {
  y = context.numeric_parameter(value_);
}

}  // namespace blockwork
