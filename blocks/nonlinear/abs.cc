#include <blockwork/blocks/nonlinear/abs.h>

#include <blockwork/blocks/block_checks.h>

#include <string>

namespace blockwork {

Abs::Abs(int size, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), zero_crossings_(zero_crossings) {
  block_checks::CheckSize("Abs", this->name(), "size", size);
  u_ = DeclareInputPort("u", size);
  y_ = DeclareVectorOutputPort("y", size, Feedthrough::On({u_}), &Abs::CalcY);
  if (!zero_crossings_) return;
  for (int i = 0; i < size; ++i) DeclareInputLevelWitness("u" + std::to_string(i) + "_zero", u_, i, 0.0);
}

void Abs::CalcY(const Context& context, VectorRef y) const {
  y = context.input(u_).cwiseAbs();
}

}  // namespace blockwork
