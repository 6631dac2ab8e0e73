#include <blockwork/blocks/adder.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

namespace blockwork {

namespace {
std::string AllPlus(const std::string& kind, const std::string& name, int n) {
  if (n <= 0 || n > limits::kMaxPorts) {  // before a string of n characters is made
    block_checks::Throw(kind, name, "num_inputs", std::to_string(n),
                        "1 to " + std::to_string(limits::kMaxPorts) + " inputs (limits::kMaxPorts)");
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
  // Sizes 1–3 get their own fixed-size member: Eigen unrolls the sums, and the
  // port calls it directly (no size switch, no size-generic register set-up).
  using Calc = void (Adder::*)(const Context&, VectorRef) const;
  const Calc calc = size_ == 1   ? &Adder::CalcFixed<1>
                    : size_ == 2 ? &Adder::CalcFixed<2>
                    : size_ == 3 ? &Adder::CalcFixed<3>
                                 : &Adder::CalcY;
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::All(), calc);
}

Adder::Adder(int num_inputs, int size, std::string name)
    : Adder(AllPlus("Adder", name, num_inputs), size, name) {}

namespace {
// y = Σ ±u_i with V = Eigen::VectorXd or a fixed-size vector. The signs and
// the input count are read into locals once: the output writes could alias
// the block's members as far as the compiler knows.
template <class V>
void SignedSum(const Context& context, const std::vector<char>& negative, int size, double* y) {
  using In = Eigen::Map<const V>;
  Eigen::Map<V> out(y, size);
  const char* neg = negative.data();
  const int n = static_cast<int>(negative.size());
  const In u0(context.input(InputPortIndex(0)).data(), size);
  if (neg[0]) out = -u0;
  else out = u0;
  for (int i = 1; i < n; ++i) {
    const In u(context.input(InputPortIndex(i)).data(), size);
    if (neg[i]) out -= u;
    else out += u;
  }
}
}  // namespace

template <int M>
void Adder::CalcFixed(const Context& context, VectorRef y) const {
  SignedSum<Eigen::Matrix<double, M, 1>>(context, negative_, M, y.data());
}

void Adder::CalcY(const Context& context, VectorRef y) const {
  SignedSum<Eigen::VectorXd>(context, negative_, size_, y.data());
}

}  // namespace blockwork
