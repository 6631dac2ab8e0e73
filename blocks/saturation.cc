#include <blockwork/blocks/saturation.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Saturation::Saturation(const Vector& lower, const Vector& upper, std::string name)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper) {
  block_checks::CheckLimits("Saturation", this->name(), lower_, upper_);
  const int n = static_cast<int>(lower_.size());
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Saturation::CalcY);
}

Saturation::Saturation(double lower, double upper, int size, std::string name)
    : Saturation(block_checks::Repeated("Saturation", name, lower, size),
                 block_checks::Repeated("Saturation", name, upper, size), name) {}

void Saturation::CalcY(const Context& context, VectorRef y) const {
  y = context.input(u_).cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace blockwork
