#include <blockwork/blocks/saturation.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork {

namespace {
Vector Broadcast(const std::string& name, double value, int size) {
  block_checks::CheckSize("Saturation", name, "size", size);
  return Vector::Constant(size, value);
}
}  // namespace

Saturation::Saturation(const Vector& lower, const Vector& upper, std::string name)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper) {
  const std::string kind = "Saturation";
  if (lower_.size() == 0) block_checks::Throw(kind, this->name(), "lower", "empty", "at least one entry");
  block_checks::CheckVectorSize(kind, this->name(), "upper", upper_, static_cast<int>(lower_.size()));
  for (int i = 0; i < lower_.size(); ++i) {
    if (std::isnan(lower_[i])) {
      block_checks::Throw(kind, this->name(), "lower", block_checks::FormatVector(lower_), "no NaN entries");
    }
    if (std::isnan(upper_[i])) {
      block_checks::Throw(kind, this->name(), "upper", block_checks::FormatVector(upper_), "no NaN entries");
    }
    if (lower_[i] > upper_[i]) {
      block_checks::Throw(kind, this->name(), "lower", block_checks::FormatVector(lower_),
                          "lower <= upper entrywise, but lower[" + std::to_string(i) + "] = " +
                              block_checks::FormatDouble(lower_[i]) + " > upper[" + std::to_string(i) +
                              "] = " + block_checks::FormatDouble(upper_[i]));
    }
  }
  const int n = static_cast<int>(lower_.size());
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Saturation::CalcY);
}

Saturation::Saturation(double lower, double upper, int size, std::string name)
    : Saturation(Broadcast(name, lower, size), Broadcast(name, upper, size), name) {}

void Saturation::CalcY(const Context& context, VectorRef y) const {
  y = context.input(u_).cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace blockwork
