// Mux: concatenates its inputs into one vector.
//
//   input ports:  u0 ... u{k-1} (sizes input_sizes[i])
//   output ports: y (size sum of input_sizes), Feedthrough::All
//   state:        none
//   equation:     y = [u0; u1; ...; u{k-1}]
//   throws:       empty list, a size <= 0
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// y = [u0; u1; ...]: concatenates its inputs (ports and equation above).
class Mux final : public LeafSystem {
 public:
  /// One input per entry of `input_sizes`. Throws blockwork::Error for an
  /// empty list or a size <= 0.
  explicit Mux(std::vector<int> input_sizes, std::string name = "mux");

  /// Input u_i, 0 <= i < input_sizes().size() (not range-checked).
  InputPortIndex u(int i) const { return InputPortIndex(i); }
  /// The output y, the concatenation (feeds through from every input).
  OutputPortIndex y() const { return y_; }
  /// The input sizes, in input order.
  const std::vector<int>& input_sizes() const { return sizes_; }
  /// The size of y, the sum of input_sizes().
  int output_size() const { return total_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  std::vector<int> sizes_;
  int total_{0};
  OutputPortIndex y_;
};

}  // namespace blockwork
