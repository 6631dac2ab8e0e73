// Mux: concatenates its inputs into one vector.
//
//   input ports:  u0 ... u{k-1} (sizes input_sizes[i])
//   output ports: y (size sum of input_sizes), Feedthrough::All
//   state:        none
//   equation:     y = [u0; u1; ...; u{k-1}]
//   throws:       empty list, a size <= 0
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

class Mux final : public LeafSystem {
 public:
  explicit Mux(std::vector<int> input_sizes, std::string name = "mux");

  InputPortIndex u(int i) const { return InputPortIndex(i); }
  OutputPortIndex y() const { return y_; }
  const std::vector<int>& input_sizes() const { return sizes_; }
  int output_size() const { return total_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  std::vector<int> sizes_;
  int total_{0};
  OutputPortIndex y_;
};

}  // namespace blockwork
