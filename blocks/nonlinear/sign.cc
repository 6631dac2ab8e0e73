#include <blockwork/blocks/nonlinear/sign.h>

#include <blockwork/blocks/block_checks.h>

#include <string>

namespace blockwork {

Sign::Sign(int size, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), zero_crossings_(zero_crossings) {
  block_checks::CheckSize("Sign", this->name(), "size", size);
  u_ = DeclareInputPort("u", size);
  y_ = DeclareVectorOutputPort("y", size, Feedthrough::On({u_}), &Sign::CalcY);
  if (!zero_crossings_) return;
  for (int i = 0; i < size; ++i) DeclareInputLevelWitness("u" + std::to_string(i) + "_zero", u_, i, 0.0);
}

void Sign::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) y(i) = u(i) > 0.0 ? 1.0 : u(i) < 0.0 ? -1.0 : 0.0;
}

}  // namespace blockwork
