#include <blockwork/blocks/nonlinear/wrap_to_range.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <limits>
#include <string>

namespace blockwork {

using block_checks::FormatDouble;

WrapToRange::WrapToRange(const Vector& low, const Vector& high, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), low_(low), high_(high), zero_crossings_(zero_crossings) {
  const std::string kind = "WrapToRange";
  const int n = static_cast<int>(low_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "low", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckVectorSize(kind, this->name(), "high", high_, n);
  block_checks::CheckFinite(kind, this->name(), "low", low_);
  block_checks::CheckFinite(kind, this->name(), "high", high_);
  for (int i = 0; i < n; ++i) {
    if (!(high_[i] > low_[i]))
      block_checks::Throw(kind, this->name(), "high", block_checks::FormatVector(high_),
                          "high > low entrywise, but high[" + std::to_string(i) + "] = " + FormatDouble(high_[i]) +
                              " <= low[" + std::to_string(i) + "] = " + FormatDouble(low_[i]));
  }
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &WrapToRange::CalcY);
  if (!zero_crossings_) return;
  // Wrap counts m (start at 0; the publish at t0 sets them from u), then the
  // time of the last witness event.
  Vector x0 = Vector::Zero(n + 1);
  x0[n] = std::numeric_limits<double>::lowest();
  DeclareDiscreteState(x0);
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double lo = low_[i], range = high_[i] - low_[i];
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_up", CrossingDirection::kRising, Feedthrough::On({u}),
        [u, i, lo, range](const Context& c) { return c.input(u)(i) - lo - (c.discrete_state()(i) + 1.0) * range; },
        [i, n](Context& c) {
          VectorMap x = c.get_mutable_discrete_state();
          x(i) += 1.0;
          x(n) = c.time();
          return EventStatus::Succeeded();
        });
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_down", CrossingDirection::kFalling, Feedthrough::On({u}),
        [u, i, lo, range](const Context& c) { return c.input(u)(i) - lo - c.discrete_state()(i) * range; },
        [i, n](Context& c) {
          VectorMap x = c.get_mutable_discrete_state();
          x(i) -= 1.0;
          x(n) = c.time();
          return EventStatus::Succeeded();
        });
  }
  DeclarePerStepPublish([this](Context& c) { return Reanchor(c); });
}

WrapToRange::WrapToRange(double low, double high, int size, std::string name, bool zero_crossings)
    : WrapToRange(block_checks::Repeated("WrapToRange", name, low, size),
                  block_checks::Repeated("WrapToRange", name, high, size), name, zero_crossings) {}

void WrapToRange::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) {
    const double range = high_[i] - low_[i];
    double w = u(i) - range * std::floor((u(i) - low_[i]) / range);
    if (!(w < high_[i]) || w < low_[i]) w = low_[i];  // rounding at the ends of the range
    y(i) = w;
  }
}

// A count u has left without a crossing is set from u; not at the instant
// of this block's own event, whose handler has just moved it.
EventStatus WrapToRange::Reanchor(Context& context) const {
  const int n = static_cast<int>(low_.size());
  VectorMap x = context.get_mutable_discrete_state();
  if (x(n) == context.time()) return EventStatus::DidNothing();
  const ConstVectorMap u = context.input(u_);
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    const double range = high_[i] - low_[i], v = u(i) - low_[i];
    if (v < x(i) * range || v > (x(i) + 1.0) * range) {
      x(i) = std::floor(v / range);
      changed = true;
    }
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

}  // namespace blockwork
