// Demux: splits one vector into consecutive pieces.
//
//   input ports:  u (size input_size = sum of output_sizes)
//   output ports: y0 ... y{k-1} (sizes output_sizes[i]), each
//                 Feedthrough::On({u})
//   state:        none
//   equation:     y_i = u[o_i : o_i + output_sizes[i]],  o_i = sum_{j<i} output_sizes[j]
//   throws:       empty list, a size <= 0, input_size != sum of output_sizes
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

class Demux final : public LeafSystem {
 public:
  Demux(int input_size, std::vector<int> output_sizes, std::string name = "demux");

  InputPortIndex u() const { return u_; }
  OutputPortIndex y(int i) const { return OutputPortIndex(i); }
  const std::vector<int>& output_sizes() const { return sizes_; }
  int input_size() const { return input_size_; }

 private:
  std::vector<int> sizes_;
  int input_size_;
  InputPortIndex u_;
};

}  // namespace blockwork
