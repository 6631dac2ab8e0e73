// Adder: signed sum of n inputs of equal size.
//
//   input ports:  u0 ... u{n-1} (each size m)
//   output ports: y (size m), Feedthrough::All
//   state:        none
//   parameters:   signs, one character per input: '+' or '-' (fixed)
//   equation:     y = sum_i s_i u_i,  s_i = +1 for '+', -1 for '-'
//   throws:       empty signs, a sign character other than '+'/'-', size <= 0,
//                 num_inputs <= 0
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

class Adder final : public LeafSystem {
 public:
  /// One input per character of `signs`, e.g. "+-+" for u0 - u1 + u2.
  Adder(const std::string& signs, int size, std::string name = "adder");
  /// `num_inputs` inputs, all added.
  Adder(int num_inputs, int size, std::string name = "adder");

  InputPortIndex u(int i) const { return InputPortIndex(i); }
  OutputPortIndex y() const { return y_; }
  const std::string& signs() const { return signs_; }
  int size() const { return size_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;  // any size
  template <int M>
  void CalcFixed(const Context& context, VectorRef y) const;  // size M (1–3)

  std::string signs_;
  int size_;
  std::vector<char> negative_;  // char, not bool: read per evaluation, no bit packing
  OutputPortIndex y_;
};

}  // namespace blockwork
