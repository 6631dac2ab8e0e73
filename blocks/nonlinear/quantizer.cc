#include <blockwork/blocks/nonlinear/quantizer.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <limits>
#include <string>

namespace blockwork {

Quantizer::Quantizer(const Vector& interval, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), q_(interval), zero_crossings_(zero_crossings) {
  const std::string kind = "Quantizer";
  const int n = static_cast<int>(q_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "interval", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckPositive(kind, this->name(), "interval", q_);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Quantizer::CalcY);
  if (!zero_crossings_) return;
  // Levels k (start at 0; the publish at t0 sets them from u), then the time
  // of the last witness event.
  Vector x0 = Vector::Zero(n + 1);
  x0[n] = std::numeric_limits<double>::lowest();
  DeclareDiscreteState(x0);
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double q = q_[i];
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_up", CrossingDirection::kRising, Feedthrough::On({u}),
        [u, i, q](const Context& c) { return c.input(u)(i) - (c.discrete_state()(i) + 0.5) * q; },
        [i, n](Context& c) {
          VectorMap x = c.get_mutable_discrete_state();
          x(i) += 1.0;
          x(n) = c.time();
          return EventStatus::Succeeded();
        });
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_down", CrossingDirection::kFalling, Feedthrough::On({u}),
        [u, i, q](const Context& c) { return c.input(u)(i) - (c.discrete_state()(i) - 0.5) * q; },
        [i, n](Context& c) {
          VectorMap x = c.get_mutable_discrete_state();
          x(i) -= 1.0;
          x(n) = c.time();
          return EventStatus::Succeeded();
        });
  }
  DeclarePerStepPublish([this](Context& c) { return Reanchor(c); });
}

Quantizer::Quantizer(double interval, int size, std::string name, bool zero_crossings)
    : Quantizer(block_checks::Repeated("Quantizer", name, interval, size), name, zero_crossings) {}

void Quantizer::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) y(i) = q_[i] * std::round(u(i) / q_[i]);
}

// A level u has left without a crossing (so no witness moved it) is set
// from u; not at the instant of this block's own event, whose handler has
// just moved the level across the mid-point u is at.
EventStatus Quantizer::Reanchor(Context& context) const {
  const int n = static_cast<int>(q_.size());
  VectorMap x = context.get_mutable_discrete_state();
  if (x(n) == context.time()) return EventStatus::DidNothing();
  const ConstVectorMap u = context.input(u_);
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    if (u(i) < (x(i) - 0.5) * q_[i] || u(i) > (x(i) + 0.5) * q_[i]) {
      x(i) = std::round(u(i) / q_[i]);
      changed = true;
    }
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

}  // namespace blockwork
