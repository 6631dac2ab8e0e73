// PidController: a continuous PID controller in parallel form with a
// filtered derivative, output limits and back-calculation anti-windup
// (Simulink's continuous PID Controller, parallel form; Drake's
// PidController acts on an error too, but takes it as desired and estimated
// states and has no filter or limits).
//
//   input ports:  e (size n), the control error (reference - measurement)
//   output ports: y (size n), Feedthrough::On({e}) when some kp or kd is not
//                 zero, else Feedthrough::None (a pure I controller)
//   state:        continuous, 2n entries: [I (n), the integral term in the
//                 units of y, named "integral<i>"; x_f (n), the derivative
//                 filter's low-passed e, named "filter<i>"]
//   parameters:   kp, ki, kd (size n each, finite, any sign: a reverse-acting
//                 loop has negative gains), filter_coefficient N (size n,
//                 finite, > 0), limits lower <= upper (size n, ±inf for none;
//                 default none), back-calculation gain kb (size n, finite,
//                 >= 0; default 0: no anti-windup), initial_integral I(t0)
//                 (size n, default zeros), derivative_at_rest (default on),
//                 zero_crossings (default on); all fixed
//   equations:    D   = kd N (e - x_f),   dx_f/dt = N (e - x_f)
//                       (so D(s) = kd N s / (s + N) e(s))
//                 u   = kp e + I + D      (unsaturated)
//                 y   = min(max(u, lower), upper)
//                 dI/dt = ki e + kb (y - u)   (back-calculation: in
//                       saturation I relaxes at rate kb toward the value
//                       that keeps u at the limit)
//   events:       derivative_at_rest: an initialization event sets
//                 x_f(t0) = e(t0), so D(t0) = 0 (no derivative kick; off:
//                 x_f(t0) = 0 and D(t0) = kd N e(t0)).
//                 zero_crossings: one witness per finite limit, "u<i>_upper"
//                 (g = u_i - upper_i) and "u<i>_lower" (g = u_i - lower_i),
//                 both directions, reading e and the state; their handlers do
//                 nothing: they make the variable-step solver stop on the
//                 corner of y (and of dI/dt).
//   throws:       empty kp, gains or limits of another size, non-finite
//                 gains, N <= 0, kb < 0, NaN limits, lower > upper, an
//                 initial integral of another size or not finite
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The fixed options of a PidController.
struct PidControllerOptions {
  Vector lower;                    ///< lower output limits, size n; empty: none (-inf)
  Vector upper;                    ///< upper output limits, size n; empty: none (+inf)
  Vector kb;                       ///< back-calculation gains (>= 0), size n; empty: zeros
  Vector initial_integral;         ///< I(t0), size n; empty: zeros
  bool derivative_at_rest{true};   ///< x_f(t0) = e(t0) (an initialization event): no derivative kick
  bool zero_crossings{true};       ///< witnesses on the output limits
};

/// y = sat(kp e + I + kd N s/(s+N) e), dI/dt = ki e + kb (y - u) (ports, state and equations above).
class PidController final : public LeafSystem {
 public:
  /// The options type (PidControllerOptions).
  using Options = PidControllerOptions;

  /// Gains per entry (n = kp.size()). Throws blockwork::Error for the
  /// parameters listed in the file comment.
  PidController(const Vector& kp, const Vector& ki, const Vector& kd, const Vector& filter_coefficient,
                std::string name = "pid", Options options = {});
  /// The same gains on each of `size` entries; throws as above and for size <= 0.
  PidController(double kp, double ki, double kd, double filter_coefficient, int size, std::string name = "pid",
                Options options = {});

  /// The error input e (size n).
  InputPortIndex e() const { return e_; }
  /// The output y, the saturated control.
  OutputPortIndex y() const { return y_; }
  /// The proportional gains.
  const Vector& kp() const { return kp_; }
  /// The integral gains.
  const Vector& ki() const { return ki_; }
  /// The derivative gains.
  const Vector& kd() const { return kd_; }
  /// The derivative filter coefficients N [1/s].
  const Vector& filter_coefficient() const { return n_; }
  /// The back-calculation gains [1/s].
  const Vector& kb() const { return kb_; }
  /// The lower output limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper output limits (+inf: none).
  const Vector& upper() const { return upper_; }
  /// Whether the derivative filter starts at rest on e(t0).
  bool derivative_at_rest() const { return at_rest_; }
  /// Whether the output limits have witness functions.
  bool zero_crossings() const { return zero_crossings_; }
  /// The vector size n.
  int size() const { return size_; }
  /// The default I(t0) (size n), as built.
  ConstVectorMap initial_integral() const { return ConstVectorMap(default_continuous_state().data(), size_); }
  /// The unsaturated control u_i = kp e + I + D of entry i in `context`
  /// (this block's context or a root context holding it).
  double unsaturated(const Context& context, int i) const;

 private:
  double Unsaturated(const Context& own, int i) const;
  void CalcY(const Context& context, VectorRef y) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  int size_;
  Vector kp_, ki_, kd_, n_, kb_, lower_, upper_;
  bool at_rest_, zero_crossings_;
  InputPortIndex e_;
  OutputPortIndex y_;
};

}  // namespace blockwork
