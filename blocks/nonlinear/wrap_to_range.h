// WrapToRange: wraps each entry into [low, high) (Drake's WrapToSystem),
// as an angle into [−π, π).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   low, high (size n each, finite, high_i > low_i);
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_wrap" with g = sin(π (u_i − low_i)/(high_i − low_i)),
//                 kBoth, handlers that do nothing. g is zero exactly where
//                 y_i jumps (u_i = low_i + k (high_i − low_i)) and continuous
//                 in u (a guard on y would jump with it and be seen as a
//                 false crossing).
//   equation:     y_i = u_i − (high_i − low_i) floor((u_i − low_i)/(high_i − low_i)),
//                 in [low_i, high_i) (a result that rounds to high_i gives low_i)
//   throws:       empty or mismatched limits, non-finite entries, high_i <= low_i
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = u wrapped into [low, high), entrywise (ports and equation above).
class WrapToRange final : public LeafSystem {
 public:
  /// Ranges per entry (n = low.size()). Throws blockwork::Error for an
  /// empty `low`, `high` of another size, non-finite entries, or high_i <= low_i.
  WrapToRange(const Vector& low, const Vector& high, std::string name = "wrap_to_range", bool zero_crossings = true);
  /// The same range on each of `size` entries; throws as above and for size <= 0.
  WrapToRange(double low, double high, int size, std::string name = "wrap_to_range", bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The lower ends of the ranges (included).
  const Vector& low() const { return low_; }
  /// The upper ends of the ranges (excluded).
  const Vector& high() const { return high_; }
  /// Whether the block declares its witnesses on the jumps.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector low_, high_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
