#include <blockwork/blocks/nonlinear/quantizer.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <string>

namespace blockwork {

Quantizer::Quantizer(const Vector& interval, std::string name, bool zero_crossings)
    : StairTracker(std::move(name)), q_(interval), zero_crossings_(zero_crossings) {
  const std::string kind = "Quantizer";
  const int n = static_cast<int>(q_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "interval", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckPositive(kind, this->name(), "interval", q_);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Quantizer::CalcY);
  if (!zero_crossings_) return;
  DeclareStairWitnesses(u_, {Vector::Zero(n), q_, -0.5, 0.5, [](double v) { return std::round(v); }});
}

Quantizer::Quantizer(double interval, int size, std::string name, bool zero_crossings)
    : Quantizer(block_checks::Repeated("Quantizer", name, interval, size), name, zero_crossings) {}

void Quantizer::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) y(i) = q_[i] * std::round(u(i) / q_[i]);
}

}  // namespace blockwork
