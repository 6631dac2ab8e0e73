// Sign: y = sign(u) in {−1, 0, 1}, entrywise (Simulink's Sign).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   size n (> 0); zero_crossings (fixed, default true):
//                 witnesses "u<i>_zero" (g = u_i), kBoth, handlers that do
//                 nothing: the solver lands where y jumps
//   equation:     y_i = 1 (u_i > 0), −1 (u_i < 0), 0 (u_i = 0)
//   throws:       size <= 0 or above limits::kMaxVectorSize
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = sign(u) in {-1, 0, 1}, entrywise (ports and equation above).
class Sign final : public LeafSystem {
 public:
  /// Of `size` entries. Throws blockwork::Error for a bad size.
  explicit Sign(int size, std::string name = "sign", bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y = sign(u) (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// Whether the block declares its witnesses at u_i = 0.
  bool zero_crossings() const { return zero_crossings_; }
  /// The size n of u and y.
  int size() const { return get_input_port(u_).size(); }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
