#include <blockwork/blocks/mux.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <numeric>

namespace blockwork {

Mux::Mux(std::vector<int> input_sizes, std::string name)
    : LeafSystem(std::move(name)), sizes_(std::move(input_sizes)) {
  block_checks::CheckSizes("Mux", this->name(), "input_sizes", sizes_);
  const long long total = std::accumulate(sizes_.begin(), sizes_.end(), 0LL);  // 64 bits: no overflow
  if (total > limits::kMaxVectorSize)
    block_checks::Throw("Mux", this->name(), "input_sizes", block_checks::FormatInts(sizes_) + " (sum " +
                        std::to_string(total) + ")", "sizes summing to at most " +
                        std::to_string(limits::kMaxVectorSize) + " (limits::kMaxVectorSize)");
  if (sizes_.size() > static_cast<std::size_t>(limits::kMaxPorts))
    block_checks::Throw("Mux", this->name(), "input_sizes", std::to_string(sizes_.size()) + " sizes",
                        "at most " + std::to_string(limits::kMaxPorts) + " inputs (limits::kMaxPorts)");
  for (int s : sizes_) DeclareInputPort("", s);  // u0, u1, ...
  total_ = static_cast<int>(total);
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
