#include <blockwork/blocks/discrete/unit_delay.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

namespace {
constexpr const char* kKind = "UnitDelay";
}  // namespace

UnitDelay::UnitDelay(int size, double period, double offset, std::string name)
    : LeafSystem(std::move(name)), period_(period), offset_(offset) {
  block_checks::CheckSize(kKind, this->name(), "size", size);
  Init(Vector::Zero(size));
}

UnitDelay::UnitDelay(const Vector& initial_value, double period, double offset, std::string name)
    : LeafSystem(std::move(name)), period_(period), offset_(offset) {
  if (initial_value.size() == 0)
    block_checks::Throw(kKind, this->name(), "initial_value", "empty", "at least one entry");
  block_checks::CheckSize(kKind, this->name(), "initial_value", static_cast<int>(initial_value.size()));
  Init(initial_value);
}

void UnitDelay::Init(const Vector& initial_value) {
  block_checks::CheckPositive(kKind, name(), "period", period_);
  block_checks::CheckNonNegative(kKind, name(), "offset", offset_);
  block_checks::CheckFinite(kKind, name(), "initial_value", initial_value);
  size_ = static_cast<int>(initial_value.size());
  Vector x0(2 * size_);
  x0 << initial_value, initial_value;
  DeclareDiscreteState(x0);
  u_ = DeclareInputPort("u", size_);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &UnitDelay::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &UnitDelay::Update);
}

void UnitDelay::CalcY(const Context& context, VectorRef y) const { y = context.discrete_state().head(size_); }

void UnitDelay::Update(const Context& context, VectorRef next) const {
  next.head(size_) = context.discrete_state().tail(size_);
  next.tail(size_) = context.input(u_);
}

}  // namespace blockwork
