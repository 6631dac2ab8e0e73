#include "blocks/adder.h"

#include "blocks/block_checks.h"

namespace blockwork {

namespace {
std::string AllPlus(const std::string& kind, const std::string& name, int n) {
  if (n <= 0) {
    block_checks::Throw(kind, name, "num_inputs", std::to_string(n), "at least one input");
  }
  return std::string(static_cast<size_t>(n), '+');
}
}  // namespace

Adder::Adder(const std::string& signs, int size, std::string name)
    : LeafSystem(std::move(name)), signs_(signs), size_(size) {
  if (signs_.empty()) {
    block_checks::Throw("Adder", this->name(), "signs", "\"\"", "one '+' or '-' per input");
  }
  for (size_t i = 0; i < signs_.size(); ++i) {
    const char c = signs_[i];
    if (c != '+' && c != '-') {
      block_checks::Throw("Adder", this->name(), "signs", "\"" + signs_ + "\"",
                          "only '+' and '-' characters (character " + std::to_string(i) + " is '" +
                              std::string(1, c) + "')");
    }
    negative_.push_back(c == '-');
  }
  block_checks::CheckSize("Adder", this->name(), "size", size_);
  for (size_t i = 0; i < signs_.size(); ++i) DeclareInputPort("", size_);  // u0, u1, ...
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::All(), &Adder::CalcY);
}

Adder::Adder(int num_inputs, int size, std::string name)
    : Adder(AllPlus("Adder", name, num_inputs), size, name) {}

namespace {
// y = Σ ±u_i. V is Eigen::VectorXd, or a fixed-size vector for the small
// sizes of typical diagrams: there Eigen unrolls the loop instead of running
// its size-generic code (alignment peeling) for two or three numbers.
template <class V>
void SignedSum(const Context& context, const std::vector<char>& negative, int size, VectorRef y) {
  using In = Eigen::Map<const V>;
  using Out = Eigen::Map<V>;
  Out out(y.data(), size);
  const In u0(context.input(InputPortIndex(0)).data(), size);
  if (negative[0]) out = -u0;
  else out = u0;
  for (size_t i = 1; i < negative.size(); ++i) {
    const In u(context.input(InputPortIndex(static_cast<int>(i))).data(), size);
    if (negative[i]) out -= u;
    else out += u;
  }
}
}  // namespace

void Adder::CalcY(const Context& context, VectorRef y) const {
  switch (size_) {
    case 1: return SignedSum<Eigen::Matrix<double, 1, 1>>(context, negative_, size_, y);
    case 2: return SignedSum<Eigen::Vector2d>(context, negative_, size_, y);
    case 3: return SignedSum<Eigen::Vector3d>(context, negative_, size_, y);
    default: return SignedSum<Eigen::VectorXd>(context, negative_, size_, y);
  }
}

}  // namespace blockwork
