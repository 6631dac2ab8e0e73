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
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(lower_[i])) DeclareInputLevelWitness("u" + std::to_string(i) + "_lower", u_, i, lower_[i]);
    if (std::isfinite(upper_[i])) DeclareInputLevelWitness("u" + std::to_string(i) + "_upper", u_, i, upper_[i]);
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
