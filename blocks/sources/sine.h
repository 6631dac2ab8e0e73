// Sine: a sine wave of time, with its first two time derivatives.
//
//   input ports:  none
//   output ports: y, ydot, yddot (size n each), Feedthrough::None
//   state:        none
//   parameters:   amplitude, frequency (angular, rad/s), phase (rad), bias
//                 (size n each, finite; any sign)
//   equations:    y     =  a sin(w t + p) + b
//                 ydot  =  a w cos(w t + p)
//                 yddot = -a w^2 sin(w t + p)
//   throws:       empty or mismatched vectors, non-finite entries
//
// The frequency is angular (rad/s), as in Simulink's Sine Wave and Drake's
// Sine: for f Hz, give 2 pi f.
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = amplitude sin(frequency t + phase) + bias, and its derivatives (ports above).
class Sine final : public LeafSystem {
 public:
  /// Per-entry parameters (n = amplitude.size()). Throws blockwork::Error for
  /// an empty `amplitude`, another parameter of another size, or a
  /// non-finite entry.
  Sine(const Vector& amplitude, const Vector& frequency, const Vector& phase, const Vector& bias,
       std::string name = "sine");
  /// The same scalars on each of `size` entries (defaults: sin(t)); throws as
  /// above and for size <= 0.
  explicit Sine(double amplitude = 1.0, double frequency = 1.0, double phase = 0.0, double bias = 0.0,
                int size = 1, std::string name = "sine");

  /// The output y = a sin(w t + p) + b.
  OutputPortIndex y() const { return y_; }
  /// The output dy/dt = a w cos(w t + p).
  OutputPortIndex ydot() const { return ydot_; }
  /// The output d2y/dt2 = -a w^2 sin(w t + p).
  OutputPortIndex yddot() const { return yddot_; }
  /// The output size n.
  int size() const { return static_cast<int>(amplitude_.size()); }
  /// The amplitudes a.
  const Vector& amplitude() const { return amplitude_; }
  /// The angular frequencies w [rad/s].
  const Vector& frequency() const { return frequency_; }
  /// The phases p [rad].
  const Vector& phase() const { return phase_; }
  /// The biases b.
  const Vector& bias() const { return bias_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void CalcYdot(const Context& context, VectorRef ydot) const;
  void CalcYddot(const Context& context, VectorRef yddot) const;

  Vector amplitude_, frequency_, phase_, bias_;
  OutputPortIndex y_, ydot_, yddot_;
};

}  // namespace blockwork
