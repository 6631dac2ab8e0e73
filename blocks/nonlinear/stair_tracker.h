// internal::StairTracker: the zero-crossing machinery of a block whose output
// jumps on an evenly spaced staircase of its input (Quantizer, WrapToRange).
//
// Entry i of input u is on stair k_i when
//   origin_i + (k_i + below) step_i <= u_i <= origin_i + (k_i + above) step_i.
// The discrete state holds k (size n) and, last, the time of the block's last
// witness event. Witness "u<i>_up" (g = u_i − origin_i − (k_i + above) step_i,
// kRising) moves k_i up and "u<i>_down" (g = u_i − origin_i − (k_i + below)
// step_i, kFalling) down: the guards are relative to the current stair, so
// they are continuous along a step and a step spanning several jumps still
// sees the first (a periodic guard such as sin(π u/q) changes sign at every
// jump and misses them in pairs; a guard on y jumps with y). A per-step
// publish (also at t0) re-anchors a stair u has left without a crossing (the
// initial stair, an input that jumped at an event) to level(v / step_i),
// v = u_i − origin_i; the guards then jump in the direction their crossing
// ignores, so there is no false event. It skips the instant of the block's
// own event. The block's output must not depend on k (docs/simulator.md:
// a publish changes no output).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::internal {

/// A LeafSystem that tracks each entry of an input on a staircase (above).
class StairTracker : public LeafSystem {
 protected:
  /// The stairs of each entry: their origins, widths (> 0, checked by the
  /// block), the fractions of a stair where u leaves it, and the stair of v / step.
  struct Stairs {
    Vector origin, step;
    double below, above;
    double (*level)(double v_over_step);
  };
  explicit StairTracker(std::string name) : LeafSystem(std::move(name)) {}
  /// Declares the discrete state, the witnesses and the re-anchoring publish for input `u`.
  void DeclareStairWitnesses(InputPortIndex u, Stairs stairs);

 private:
  EventStatus Reanchor(Context& context) const;

  InputPortIndex tracked_;
  Stairs stairs_{};
};

}  // namespace blockwork::internal
