#include <blockwork/blocks/nonlinear/dead_zone.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <string>

namespace blockwork {

DeadZone::DeadZone(const Vector& lower, const Vector& upper, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper), zero_crossings_(zero_crossings) {
  block_checks::CheckLimits("DeadZone", this->name(), lower_, upper_);
  const int n = static_cast<int>(lower_.size());
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &DeadZone::CalcY);
  if (!zero_crossings_) return;
  const InputPortIndex u = u_;
  auto declare = [&](int i, const char* suffix, double limit) {
    if (!std::isfinite(limit)) return;
    DeclareWitnessFunction(
        "u" + std::to_string(i) + suffix, CrossingDirection::kBoth, Feedthrough::On({u}),
        [u, i, limit](const Context& c) { return c.input(u)(i) - limit; },
        [](Context&) { return EventStatus::DidNothing(); });
  };
  for (int i = 0; i < n; ++i) {
    declare(i, "_lower", lower_[i]);
    declare(i, "_upper", upper_[i]);
  }
}

DeadZone::DeadZone(double lower, double upper, int size, std::string name, bool zero_crossings)
    : DeadZone(block_checks::Repeated("DeadZone", name, lower, size),
               block_checks::Repeated("DeadZone", name, upper, size), name, zero_crossings) {}

void DeadZone::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) {
    if (u(i) > upper_[i]) y(i) = u(i) - upper_[i];
    else if (u(i) < lower_[i]) y(i) = u(i) - lower_[i];
    else y(i) = 0.0;
  }
}

}  // namespace blockwork
