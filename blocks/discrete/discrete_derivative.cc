#include <blockwork/blocks/discrete/discrete_derivative.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

namespace {
constexpr const char* kKind = "DiscreteDerivative";
}  // namespace

DiscreteDerivative::DiscreteDerivative(int size, double period, bool suppress_initial_transient, double offset,
                                       std::string name)
    : LeafSystem(std::move(name)), size_(size), period_(period), suppress_(suppress_initial_transient),
      offset_(offset) {
  block_checks::CheckSize(kKind, this->name(), "size", size_);
  block_checks::CheckPositive(kKind, this->name(), "period", period_);
  block_checks::CheckNonNegative(kKind, this->name(), "offset", offset_);
  DeclareDiscreteState(Vector::Zero(2 * size_ + 1));
  u_ = DeclareInputPort("u", size_);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &DiscreteDerivative::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &DiscreteDerivative::Update);
}

void DiscreteDerivative::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap x = context.discrete_state();
  if (suppress_ && x[2 * size_] < 2.0) {
    y.setZero();
    return;
  }
  y = (x.head(size_) - x.segment(size_, size_)) / period_;
}

void DiscreteDerivative::Update(const Context& context, VectorRef next) const {
  const ConstVectorMap x = context.discrete_state();
  next.segment(size_, size_) = x.head(size_);
  next.head(size_) = context.input(u_);
  next[2 * size_] = x[2 * size_] < 2.0 ? x[2 * size_] + 1.0 : 2.0;
}

}  // namespace blockwork
