#include <blockwork/blocks/nonlinear/relay.h>

#include <blockwork/blocks/block_checks.h>

#include <string>

namespace blockwork {

using block_checks::FormatDouble;

Relay::Relay(const Vector& switch_on_point, const Vector& switch_off_point, const Vector& on_value,
             const Vector& off_value, std::string name, Options options)
    : LeafSystem(std::move(name)), on_point_(switch_on_point), off_point_(switch_off_point),
      on_value_(on_value), off_value_(off_value), initial_on_(options.initial_on),
      zero_crossings_(options.zero_crossings) {
  const std::string kind = "Relay";
  const int n = static_cast<int>(on_point_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "switch_on_point", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckVectorSize(kind, this->name(), "switch_off_point", off_point_, n);
  block_checks::CheckVectorSize(kind, this->name(), "on_value", on_value_, n);
  block_checks::CheckVectorSize(kind, this->name(), "off_value", off_value_, n);
  block_checks::CheckFinite(kind, this->name(), "switch_on_point", on_point_);
  block_checks::CheckFinite(kind, this->name(), "switch_off_point", off_point_);
  block_checks::CheckFinite(kind, this->name(), "on_value", on_value_);
  block_checks::CheckFinite(kind, this->name(), "off_value", off_value_);
  for (int i = 0; i < n; ++i) {
    if (on_point_[i] < off_point_[i])
      block_checks::Throw(kind, this->name(), "switch_on_point", block_checks::FormatVector(on_point_),
                          "switch_on_point >= switch_off_point entrywise, but switch_on_point[" + std::to_string(i) +
                              "] = " + FormatDouble(on_point_[i]) + " < switch_off_point[" + std::to_string(i) +
                              "] = " + FormatDouble(off_point_[i]));
  }

  DeclareDiscreteState(Vector::Constant(n, initial_on_ ? 1.0 : 0.0));
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Relay::CalcY);
  DeclarePerStepPublish([this](Context& c) { return FollowInput(c); });
  if (!zero_crossings_) return;
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double on = on_point_[i], off = off_point_[i];
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_on", CrossingDirection::kRising, Feedthrough::On({u}),
        [u, i, on](const Context& c) { return c.input(u)(i) - on; },
        [i](Context& c) {
          c.get_mutable_discrete_state()(i) = 1.0;
          return EventStatus::Succeeded();
        });
    DeclareWitnessFunction(
        "u" + std::to_string(i) + "_off", CrossingDirection::kFalling, Feedthrough::On({u}),
        [u, i, off](const Context& c) { return c.input(u)(i) - off; },
        [i](Context& c) {
          c.get_mutable_discrete_state()(i) = 0.0;
          return EventStatus::Succeeded();
        });
  }
}

Relay::Relay(double switch_on_point, double switch_off_point, double on_value, double off_value, int size,
             std::string name, Options options)
    : Relay(block_checks::Repeated("Relay", name, switch_on_point, size),
            block_checks::Repeated("Relay", name, switch_off_point, size),
            block_checks::Repeated("Relay", name, on_value, size),
            block_checks::Repeated("Relay", name, off_value, size), name, options) {}

void Relay::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  const ConstVectorMap mode = context.discrete_state();
  for (int i = 0; i < u.size(); ++i) {
    const bool on = u(i) > on_point_[i] || (!(u(i) < off_point_[i]) && mode(i) != 0.0);
    y(i) = on ? on_value_[i] : off_value_[i];
  }
}

// Outside the band the output does not depend on the mode, so setting the
// mode to the side u is on changes no output.
EventStatus Relay::FollowInput(Context& context) const {
  const ConstVectorMap u = context.input(u_);
  VectorMap mode = context.get_mutable_discrete_state();
  bool changed = false;
  for (int i = 0; i < u.size(); ++i) {
    const double m = u(i) > on_point_[i] ? 1.0 : u(i) < off_point_[i] ? 0.0 : mode(i);
    changed = changed || m != mode(i);
    mode(i) = m;
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

}  // namespace blockwork
