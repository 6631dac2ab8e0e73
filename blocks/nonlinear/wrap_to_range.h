// WrapToRange: wraps each entry into [low, high) (Drake's WrapToSystem),
// as an angle into [−π, π).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        with zero_crossings: discrete wrap count m (size n), the
//                 range period u is in, plus the time of the block's last
//                 witness event (one entry, last)
//   parameters:   low, high (size n each, finite, high_i > low_i);
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_up" (g = u_i − low_i − (m_i + 1) r_i, kRising,
//                 handler m_i := m_i + 1) and "u<i>_down"
//                 (g = u_i − low_i − m_i r_i, kFalling, handler
//                 m_i := m_i − 1), r_i = high_i − low_i: the solver lands on
//                 every jump of y. As for Quantizer, the guards are relative
//                 to the current period, which changes only at their own
//                 events (continuous along a step; a step spanning several
//                 wraps still sees the first; a periodic guard would miss
//                 them in pairs, a guard on y would jump with it). A per-step
//                 publish (also at t0) re-anchors a count u has left without
//                 a crossing (the guards then jump in the direction their
//                 crossing ignores), except at the instant of the block's own
//                 event. y never depends on m.
//   equation:     y_i = u_i − (high_i − low_i) floor((u_i − low_i)/(high_i − low_i)),
//                 in [low_i, high_i) (a result that rounds to high_i gives low_i)
//   throws:       empty or mismatched limits, non-finite entries, high_i <= low_i
#pragma once

#include <blockwork/blocks/nonlinear/stair_tracker.h>

#include <string>

namespace blockwork {

/// y = u wrapped into [low, high), entrywise (ports and equation above).
class WrapToRange final : public internal::StairTracker {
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
