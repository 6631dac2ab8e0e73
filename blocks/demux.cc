#include <blockwork/blocks/demux.h>

#include <blockwork/blocks/block_checks.h>

#include <numeric>

namespace blockwork {

Demux::Demux(int input_size, std::vector<int> output_sizes, std::string name)
    : LeafSystem(std::move(name)), sizes_(std::move(output_sizes)), input_size_(input_size) {
  block_checks::CheckSize("Demux", this->name(), "input_size", input_size_);
  block_checks::CheckSizes("Demux", this->name(), "output_sizes", sizes_);
  const long long total = std::accumulate(sizes_.begin(), sizes_.end(), 0LL);  // 64 bits: no overflow
  if (total != input_size_) {
    block_checks::Throw("Demux", this->name(), "output_sizes",
                        block_checks::FormatInts(sizes_) + " (sum " + std::to_string(total) + ")",
                        "sizes summing to input_size " + std::to_string(input_size_));
  }
  u_ = DeclareInputPort("u", input_size_);
  int offset = 0;
  for (int s : sizes_) {
    const InputPortIndex u = u_;
    DeclareVectorOutputPort("", s, Feedthrough::On({u_}),
                            [u, offset, s](const Context& c, VectorRef y) {
                              y = c.input(u).segment(offset, s);
                            });
    offset += s;
  }
}

}  // namespace blockwork
