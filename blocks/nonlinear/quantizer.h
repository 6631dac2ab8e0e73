// Quantizer: rounds each entry to a multiple of its interval (Simulink's
// Quantizer).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        with zero_crossings: discrete level k (size n), the
//                 interval u is in, plus the time of the block's last
//                 witness event (one entry, last)
//   parameters:   interval q (size n, > 0, finite);
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_up" (g = u_i − (k_i + 1/2) q_i, kRising, handler
//                 k_i := k_i + 1) and "u<i>_down" (g = u_i − (k_i − 1/2) q_i,
//                 kFalling, handler k_i := k_i − 1), so the solver lands on
//                 every jump of y. The guards are relative to the current
//                 interval, which changes only at their own events: they are
//                 continuous along a step, and a step that spans several
//                 jumps still sees the first one (a periodic guard such as
//                 sin(π (u/q − 1/2)) changes sign at every jump and misses
//                 them in pairs on a long step; a guard on y jumps with y and
//                 is seen as a false crossing). A per-step publish (also at
//                 t0) re-anchors a level u has left without a crossing (the
//                 initial level, an input that jumped at an event): the
//                 guards then jump in the direction their crossing ignores,
//                 so no false event; it skips the instant of the block's own
//                 event. y never depends on k. (The machinery is
//                 internal::StairTracker, shared with WrapToRange.)
//   equation:     y_i = q_i round(u_i / q_i), halves rounded away from zero
//                 (std::round, like MATLAB's round): u = q/2 gives q,
//                 u = −q/2 gives −q
//   throws:       empty interval, an entry <= 0 or not finite
#pragma once

#include <blockwork/blocks/nonlinear/stair_tracker.h>

#include <string>

namespace blockwork {

/// y = q round(u / q), entrywise (ports and equation above).
class Quantizer final : public internal::StairTracker {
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
