#include <blockwork/blocks/discrete/discrete_time_delay.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <cmath>

namespace blockwork {

namespace {
constexpr const char* kKind = "DiscreteTimeDelay";
}  // namespace

DiscreteTimeDelay::DiscreteTimeDelay(int size, double period, int delay_steps, const Vector& initial_history,
                                     double offset, std::string name)
    : LeafSystem(std::move(name)), size_(size), period_(period), steps_(delay_steps), offset_(offset) {
  block_checks::CheckSize(kKind, this->name(), "size", size_);
  block_checks::CheckPositive(kKind, this->name(), "period", period_);
  block_checks::CheckNonNegative(kKind, this->name(), "offset", offset_);
  if (steps_ < 1) block_checks::Throw(kKind, this->name(), "delay_steps", std::to_string(steps_), "an integer >= 1");
  // The state holds n*(N+1) + 1 numbers: bounded like any vector of a block.
  if (static_cast<long long>(size_) * (steps_ + 1LL) + 1 > limits::kMaxVectorSize)
    block_checks::Throw(kKind, this->name(), "delay_steps", std::to_string(steps_),
                        "size * (delay_steps + 1) + 1 <= " + std::to_string(limits::kMaxVectorSize));
  const int n = size_, ring = size_ * steps_;
  Vector history(ring);
  if (initial_history.size() == 0) {
    history.setZero();
  } else if (initial_history.size() == n) {
    for (int j = 0; j < steps_; ++j) history.segment(j * n, n) = initial_history;
  } else if (initial_history.size() == ring) {
    history = initial_history;
  } else {
    block_checks::Throw(kKind, this->name(), "initial_history",
                        std::to_string(initial_history.size()) + " entries",
                        "0, size (" + std::to_string(n) + ") or size * delay_steps (" + std::to_string(ring) +
                            ") entries");
  }
  block_checks::CheckFinite(kKind, this->name(), "initial_history", history);
  Vector x0(n + ring + 1);
  x0 << history.head(n), history, 0.0;  // slot 0 holds the oldest sample u(t_{-N})
  DeclareDiscreteState(x0);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &DiscreteTimeDelay::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &DiscreteTimeDelay::Update);
}

void DiscreteTimeDelay::CalcY(const Context& context, VectorRef y) const {
  y = context.discrete_state().head(size_);
}

EventStatus DiscreteTimeDelay::Update(const Context& context, VectorRef next) const {
  const ConstVectorMap x = context.discrete_state();
  const int n = size_;
  const double index = x[n + n * steps_];
  if (!(index >= 0.0 && index < steps_ && index == std::floor(index)))  // a state set from outside
    return EventStatus::Failed("the ring buffer's slot (discrete state " + std::to_string(n + n * steps_) + ") is " +
                               block_checks::FormatDouble(index) + "; expected an integer in 0.." +
                               std::to_string(steps_ - 1));
  const int slot = static_cast<int>(index);
  const int start = n + slot * n;
  next.head(n) = x.segment(start, n);
  next.segment(start, n) = context.input(u_);
  next[n + n * steps_] = static_cast<double>((slot + 1) % steps_);
  return EventStatus::Succeeded();
}

}  // namespace blockwork
