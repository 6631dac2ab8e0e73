// Relay: a switch with hysteresis (Simulink's Relay). Each entry is on or
// off; it turns on when u rises above switch_on_point and off when u falls
// below switch_off_point, and keeps its mode in between.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        discrete mode (size n): 1 on, 0 off; starts at initial_on
//   parameters:   switch_on_point, switch_off_point (size n, finite,
//                 switch_on_point_i >= switch_off_point_i), on_value,
//                 off_value (size n, finite), initial_on (fixed);
//                 zero_crossings (fixed, default true): witnesses
//                 "u<i>_on" (g = u_i − switch_on_point_i, kRising, handler
//                 mode_i := 1) and "u<i>_off" (g = u_i − switch_off_point_i,
//                 kFalling, handler mode_i := 0): the solver lands on each
//                 switching time and the handler switches the mode there
//   equations:    y_i = on_value_i                          if u_i > switch_on_point_i
//                       off_value_i                         if u_i < switch_off_point_i
//                       mode_i ? on_value_i : off_value_i   otherwise
//   events:       a per-step publish (also at t0) keeps the mode equal to
//                 the side of the band u is on (mode_i := 1 above the on
//                 point, 0 below the off point; y unchanged by it): it sets
//                 the mode from u(t0), follows an input that jumps across
//                 the band at an event (no crossing to locate), and is how
//                 the mode follows u with zero_crossings off (then the
//                 switch happens within a step, as Simulink does without
//                 zero-crossing detection).
//   throws:       empty or mismatched sizes, non-finite entries,
//                 switch_on_point_i < switch_off_point_i
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The fixed options of a Relay.
struct RelayOptions {
  bool initial_on{false};     ///< the mode at t0 when u(t0) is inside the band
  bool zero_crossings{true};  ///< declare the switching witnesses
};

/// A relay with hysteresis: on above switch_on_point, off below switch_off_point (ports above).
class Relay final : public LeafSystem {
 public:
  /// The options type (RelayOptions).
  using Options = RelayOptions;

  /// Per-entry points and values (n = switch_on_point.size()). Throws
  /// blockwork::Error for an empty `switch_on_point`, sizes that differ,
  /// non-finite entries, or switch_on_point_i < switch_off_point_i.
  Relay(const Vector& switch_on_point, const Vector& switch_off_point, const Vector& on_value,
        const Vector& off_value, std::string name = "relay", Options options = {});
  /// The same scalars on each of `size` entries; throws as above and for size <= 0.
  Relay(double switch_on_point, double switch_off_point, double on_value, double off_value, int size,
        std::string name = "relay", Options options = {});

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// Where an entry turns on (u rising above it).
  const Vector& switch_on_point() const { return on_point_; }
  /// Where an entry turns off (u falling below it).
  const Vector& switch_off_point() const { return off_point_; }
  /// The output when on.
  const Vector& on_value() const { return on_value_; }
  /// The output when off.
  const Vector& off_value() const { return off_value_; }
  /// The mode at t0 when u(t0) is inside the band.
  bool initial_on() const { return initial_on_; }
  /// Whether the block declares its switching witnesses.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  EventStatus FollowInput(Context& context) const;

  Vector on_point_, off_point_, on_value_, off_value_;
  bool initial_on_, zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
