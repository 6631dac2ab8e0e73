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

void Adder::CalcY(const Context& context, VectorRef y) const {
  // The first term is assigned (not added to zero): one pass fewer.
  if (negative_[0]) y = -context.input(InputPortIndex(0));
  else y = context.input(InputPortIndex(0));
  const int n = static_cast<int>(negative_.size());
  for (int i = 1; i < n; ++i) {
    if (negative_[i]) {
      y -= context.input(InputPortIndex(i));
    } else {
      y += context.input(InputPortIndex(i));
    }
  }
}

}  // namespace blockwork
