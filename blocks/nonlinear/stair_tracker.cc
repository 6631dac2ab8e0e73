#include <blockwork/blocks/nonlinear/stair_tracker.h>

#include <limits>

namespace blockwork::internal {

void StairTracker::DeclareStairWitnesses(InputPortIndex u, Stairs stairs) {
  tracked_ = u;
  stairs_ = std::move(stairs);
  const int n = static_cast<int>(stairs_.step.size());
  // Stairs k (start at 0; the publish at t0 sets them from u), then the time
  // of the last witness event.
  Vector x0 = Vector::Zero(n + 1);
  x0[n] = std::numeric_limits<double>::lowest();
  DeclareDiscreteState(x0);
  // Moves stair i by `by` at the crossing and stamps the time.
  auto move = [n](int i, double by) {
    return [i, n, by](Context& c) {
      VectorMap x = c.get_mutable_discrete_state();
      x(i) += by;
      x(n) = c.time();
      return EventStatus::Succeeded();
    };
  };
  for (int i = 0; i < n; ++i) {
    const double origin = stairs_.origin[i], step = stairs_.step[i];
    const double above = stairs_.above, below = stairs_.below;
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_up", CrossingDirection::kRising, Feedthrough::On({u}),
        [u, i, origin, step, above](const Context& c) {
          return c.input(u)(i) - origin - (c.discrete_state()(i) + above) * step;
        },
        move(i, 1.0));
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_down", CrossingDirection::kFalling, Feedthrough::On({u}),
        [u, i, origin, step, below](const Context& c) {
          return c.input(u)(i) - origin - (c.discrete_state()(i) + below) * step;
        },
        move(i, -1.0));
  }
  DeclarePerStepPublish([this](Context& c) { return Reanchor(c); });
}

EventStatus StairTracker::Reanchor(Context& context) const {
  const int n = static_cast<int>(stairs_.step.size());
  VectorMap x = context.get_mutable_discrete_state();
  if (x(n) == context.time()) return EventStatus::DidNothing();
  const ConstVectorMap u = context.input(tracked_);
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    const double step = stairs_.step[i], v = u(i) - stairs_.origin[i];
    if (v < (x(i) + stairs_.below) * step || v > (x(i) + stairs_.above) * step) {
      x(i) = stairs_.level(v / step);
      changed = true;
    }
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

}  // namespace blockwork::internal
