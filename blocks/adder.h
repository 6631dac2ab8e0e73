// Adder: signed sum of n inputs of equal size.
//
//   input ports:  u0 ... u{n-1} (each size m)
//   output ports: y (size m), Feedthrough::All
//   state:        none
//   parameters:   signs, one character per input: '+' or '-' (fixed)
//   equation:     y = sum_i s_i u_i,  s_i = +1 for '+', -1 for '-'
//   throws:       empty signs, a sign character other than '+'/'-', size <= 0,
//                 num_inputs <= 0
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// y = Σ s_i u_i: the signed sum of n inputs of equal size (ports and equation above).
class Adder final : public LeafSystem {
 public:
  /// One input per character of `signs`: "+-+" makes u0 - u1 + u2.
  /// Throws blockwork::Error for empty `signs`, a character other than
  /// '+'/'-', or size <= 0.
  Adder(const std::string& signs, int size, std::string name = "adder");
  /// `num_inputs` inputs, all added. Throws for num_inputs <= 0 or size <= 0.
  Adder(int num_inputs, int size, std::string name = "adder");

  /// Input u_i, 0 <= i < signs().size() (not range-checked).
  InputPortIndex u(int i) const { return InputPortIndex(i); }
  /// The output y, the signed sum (feeds through from every input).
  OutputPortIndex y() const { return y_; }
  /// One sign character per input, '+' or '-', in input order.
  const std::string& signs() const { return signs_; }
  /// The common size m of every input and of y.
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
