// Quantizer: rounds each entry to a multiple of its interval (Simulink's
// Quantizer).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   interval q (size n, > 0, finite);
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_step" with g = sin(π (u_i/q_i − 1/2)), kBoth,
//                 handlers that do nothing. g is zero exactly at the
//                 mid-points u_i = (k + 1/2) q_i where y_i jumps, and
//                 continuous in u (a guard such as u − (y + q/2) would jump
//                 with y and be seen as a false crossing), so the solver
//                 lands on every jump, whichever interval u is in.
//   equation:     y_i = q_i round(u_i / q_i), halves rounded away from zero
//                 (std::round, like MATLAB's round): u = q/2 gives q,
//                 u = −q/2 gives −q
//   throws:       empty interval, an entry <= 0 or not finite
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = q round(u / q), entrywise (ports and equation above).
class Quantizer final : public LeafSystem {
 public:
  /// One interval per entry (n = interval.size()). Throws blockwork::Error
  /// for an empty `interval` or an entry <= 0 or not finite.
  explicit Quantizer(const Vector& interval, std::string name = "quantizer", bool zero_crossings = true);
  /// The same interval on each of `size` entries; throws as above and for size <= 0.
  Quantizer(double interval, int size, std::string name = "quantizer", bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The quantization intervals q.
  const Vector& interval() const { return q_; }
  /// Whether the block declares its witnesses on the jumps.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector q_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
