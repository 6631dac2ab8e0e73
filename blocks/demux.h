// Demux: splits one vector into consecutive pieces.
//
//   input ports:  u (size input_size = sum of output_sizes)
//   output ports: y0 ... y{k-1} (sizes output_sizes[i]), each
//                 Feedthrough::On({u})
//   state:        none
//   equation:     y_i = u[o_i : o_i + output_sizes[i]],  o_i = sum_{j<i} output_sizes[j]
//   throws:       empty list, a size <= 0, input_size != sum of output_sizes
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// Splits u into consecutive pieces y0 ... y{k-1} (ports and equation above).
class Demux final : public LeafSystem {
 public:
  /// One output per entry of `output_sizes`. Throws blockwork::Error for an
  /// empty list, a size <= 0, or input_size != the sum of output_sizes.
  Demux(int input_size, std::vector<int> output_sizes, std::string name = "demux");

  /// The input u (size input_size()).
  InputPortIndex u() const { return u_; }
  /// Output y_i, 0 <= i < output_sizes().size() (not range-checked).
  OutputPortIndex y(int i) const { return OutputPortIndex(i); }
  /// The output sizes, in output order.
  const std::vector<int>& output_sizes() const { return sizes_; }
  /// The size of u, the sum of output_sizes().
  int input_size() const { return input_size_; }

 private:
  std::vector<int> sizes_;
  int input_size_;
  InputPortIndex u_;
};

}  // namespace blockwork
