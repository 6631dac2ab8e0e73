#include <blockwork/blocks/saturation.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <string>

namespace blockwork {

Saturation::Saturation(const Vector& lower, const Vector& upper, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper), zero_crossings_(zero_crossings) {
  block_checks::CheckLimits("Saturation", this->name(), lower_, upper_);
  const int n = static_cast<int>(lower_.size());
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Saturation::CalcY);
  if (!zero_crossings_) return;
  // One witness per finite limit, where y's slope jumps; the handlers do
  // nothing (the solver only has to stop there).
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(lower_[i])) DeclareInputLevelWitness("u" + std::to_string(i) + "_lower", u_, i, lower_[i]);
    if (std::isfinite(upper_[i])) DeclareInputLevelWitness("u" + std::to_string(i) + "_upper", u_, i, upper_[i]);
  }
}

Saturation::Saturation(double lower, double upper, int size, std::string name, bool zero_crossings)
    : Saturation(block_checks::Repeated("Saturation", name, lower, size),
                 block_checks::Repeated("Saturation", name, upper, size), name, zero_crossings) {}

void Saturation::CalcY(const Context& context, VectorRef y) const {
  y = context.input(u_).cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace blockwork
