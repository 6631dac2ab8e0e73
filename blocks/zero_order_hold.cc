#include <blockwork/blocks/zero_order_hold.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

ZeroOrderHold::ZeroOrderHold(int size, double period, double offset, std::string name)
    : LeafSystem(std::move(name)), period_(period), offset_(offset) {
  block_checks::CheckSize("ZeroOrderHold", this->name(), "size", size);
  Init(Vector::Zero(size));
}

ZeroOrderHold::ZeroOrderHold(const Vector& initial_value, double period, double offset,
                             std::string name)
    : LeafSystem(std::move(name)), period_(period), offset_(offset) {
  if (initial_value.size() == 0) {
    block_checks::Throw("ZeroOrderHold", this->name(), "initial_value", "empty", "at least one entry");
  }
  Init(initial_value);
}

void ZeroOrderHold::Init(const Vector& initial_value) {
  const std::string kind = "ZeroOrderHold";
  block_checks::CheckPositive(kind, name(), "period", period_);
  block_checks::CheckNonNegative(kind, name(), "offset", offset_);
  block_checks::CheckFinite(kind, name(), "initial_value", initial_value);
  const int n = static_cast<int>(initial_value.size());
  DeclareDiscreteState(initial_value);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &ZeroOrderHold::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &ZeroOrderHold::Update);
}

void ZeroOrderHold::CalcY(const Context& context, VectorRef y) const { y = context.discrete_state(); }

void ZeroOrderHold::Update(const Context& context, VectorRef next) const { next = context.input(u_); }

}  // namespace blockwork
