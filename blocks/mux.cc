#include <blockwork/blocks/mux.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Mux::Mux(std::vector<int> input_sizes, std::string name)
    : LeafSystem(std::move(name)), sizes_(std::move(input_sizes)) {
  block_checks::CheckSizes("Mux", this->name(), "input_sizes", sizes_);
  for (int s : sizes_) {
    DeclareInputPort("", s);  // u0, u1, ...
    total_ += s;
  }
  y_ = DeclareVectorOutputPort("y", total_, Feedthrough::All(), &Mux::CalcY);
}

void Mux::CalcY(const Context& context, VectorRef y) const {
  int offset = 0;
  for (size_t i = 0; i < sizes_.size(); ++i) {
    y.segment(offset, sizes_[i]) = context.input(InputPortIndex(static_cast<int>(i)));
    offset += sizes_[i];
  }
}

}  // namespace blockwork
