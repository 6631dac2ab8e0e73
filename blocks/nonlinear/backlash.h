// Backlash: the play operator (Simulink's Backlash). Each output entry
// follows u − w/2 while u pushes it up, u + w/2 while u pushes it down, and
// holds its value while u moves within the deadband of width w around it.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        discrete y_hold (size n), the output at the end of the
//                 last step; starts at initial_output
//   parameters:   width w (size n, >= 0, finite), initial_output (size n,
//                 finite); zero_crossings (fixed, default true): for each
//                 entry with w_i > 0 the witnesses "u<i>_up"
//                 (g = u_i − w_i/2 − y_hold_i, kRising) and "u<i>_down"
//                 (g = u_i + w_i/2 − y_hold_i, kFalling), handlers that do
//                 nothing: the solver lands where the input engages (where
//                 y starts to move)
//   equation:     y_i = clamp(y_hold_i, u_i − w_i/2, u_i + w_i/2)
//   events:       a per-step publish (also at t0) re-anchors
//                 y_hold := y. It changes no output value (y is continuous
//                 across it), so it needs no integrator restart; it is what
//                 makes y hold when the input reverses. While engaged the
//                 anchor moves with u, so the engaging guard of that side
//                 jumps to 0 at each step end: it then falls only after a
//                 reversal, a crossing of the wrong direction, which the
//                 root finder ignores; the guard of the other side stays
//                 <= −w_i (or >= w_i): no false crossing either way.
//   exactness:    y is the exact play operator when the input's turning
//                 points are step ends (breakpoints or events, as for a
//                 triangle wave from a TimeFunctionSource with its corners
//                 as breakpoints). A turning point inside a step is held at
//                 the step's larger end value instead of the peak: the error
//                 is at most the input's overshoot within that step (the
//                 block cannot see du/dt to locate the turning point).
//   throws:       empty or mismatched sizes, a width < 0 or not finite, a
//                 non-finite initial output
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The play operator with deadband width w (ports and equation above).
class Backlash final : public LeafSystem {
 public:
  /// Per-entry widths (n = width.size()) and initial outputs (empty: zeros).
  /// Throws blockwork::Error for an empty `width`, an entry < 0 or not
  /// finite, or an initial output not finite or not of size n.
  explicit Backlash(const Vector& width, const Vector& initial_output = Vector(), std::string name = "backlash",
                    bool zero_crossings = true);
  /// The same width and initial output on each of `size` entries; throws as
  /// above and for size <= 0.
  Backlash(double width, double initial_output, int size, std::string name = "backlash",
           bool zero_crossings = true);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The deadband widths w.
  const Vector& width() const { return width_; }
  /// Whether the block declares its witnesses on engagement.
  bool zero_crossings() const { return zero_crossings_; }
  /// y(t0) before u pushes it (size n), as built.
  const Vector& initial_output() const { return default_discrete_state(); }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  EventStatus Reanchor(Context& context) const;

  Vector width_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
