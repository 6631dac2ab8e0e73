// DiscreteIntegrator: a sampled integrator, y ≈ y0 + K ∫ u dt, by forward
// Euler, backward Euler or the trapezoidal rule (Simulink's Discrete-Time
// Integrator, with its output initial condition; Drake's
// DiscreteTimeIntegrator is the forward Euler one).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None: computed at the ticks from
//                 the sample taken there and held between them
//   state:        discrete, 2n + 1 entries: [y (n), u at the last tick (n),
//                 1 once the first tick has run]
//   parameters:   gain K (size n, finite, any sign), period T > 0,
//                 offset >= 0, method "forward_euler" (default),
//                 "backward_euler" or "trapezoidal", initial_value y0
//                 (size n, default zeros), optional limits lower <= upper
//                 (size n each, ±inf for none; y0 must lie within them)
//   equations:    ticks t_k = offset + k*T, u_k = u(t_k); y_k is y on
//                 [t_k, t_{k+1}) (at the tick too, once its events ran):
//                   y = y0 before t_0,  y_0 = y0,  and for k >= 1
//                   forward_euler:  y_k = sat(y_{k-1} + K T u_{k-1})
//                   backward_euler: y_k = sat(y_{k-1} + K T u_k)
//                   trapezoidal:    y_k = sat(y_{k-1} + K T (u_k + u_{k-1}) / 2)
//                 so y_k ≈ y0 + K ∫_{t_0}^{t_k} u dt; sat clamps entrywise to
//                 [lower, upper] (the state is saturated: no windup).
//   throws:       empty or non-finite gain, sizes that disagree, period <= 0
//                 or not finite, offset < 0, an unknown method (listing the
//                 valid ones), NaN limits, lower > upper, y0 outside them
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// How a discrete integrator advances from tick k-1 to tick k.
enum class DiscreteIntegrationMethod {
  kForwardEuler,   ///< "forward_euler": the increment uses u at tick k-1
  kBackwardEuler,  ///< "backward_euler": the increment uses u at tick k
  kTrapezoidal     ///< "trapezoidal": the mean of the two
};

/// "forward_euler", "backward_euler" or "trapezoidal".
const char* to_string(DiscreteIntegrationMethod method);
/// The method named `text`; any other text throws blockwork::Error in the
/// block_checks form ("<kind> '<name>': parameter 'method' is ...; expected
/// one of forward_euler, backward_euler, trapezoidal").
DiscreteIntegrationMethod ParseDiscreteIntegrationMethod(const std::string& kind, const std::string& name,
                                                         const std::string& text);

/// The fixed options of a DiscreteIntegrator.
struct DiscreteIntegratorOptions {
  /// The integration rule (see the equations above).
  DiscreteIntegrationMethod method{DiscreteIntegrationMethod::kForwardEuler};
  double offset{0.0};     ///< the first tick [s], >= 0
  Vector initial_value;   ///< y0, size n; empty: zeros
  Vector lower;           ///< lower limits, size n; empty: none (-inf)
  Vector upper;           ///< upper limits, size n; empty: none (+inf)
};

/// y_k = sat(y_{k-1} + K T ·(method's u)), held between ticks (ports, state and equations above).
class DiscreteIntegrator final : public LeafSystem {
 public:
  /// The options type (DiscreteIntegratorOptions).
  using Options = DiscreteIntegratorOptions;

  /// One integrator per entry of `gain` (n = gain.size()). Throws
  /// blockwork::Error for the parameters listed in the file comment.
  DiscreteIntegrator(const Vector& gain, double period, std::string name = "discrete_integrator",
                     Options options = {});
  /// The same gain on each of `size` entries; throws as above and for size <= 0.
  DiscreteIntegrator(double gain, int size, double period, std::string name = "discrete_integrator",
                     Options options = {});

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the held integral (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The gains K.
  const Vector& gain() const { return gain_; }
  /// The sample period T [s].
  double period() const { return period_; }
  /// The first tick [s].
  double offset() const { return offset_; }
  /// The integration rule.
  DiscreteIntegrationMethod method() const { return method_; }
  /// The lower limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper limits (+inf: none).
  const Vector& upper() const { return upper_; }
  /// The vector size n.
  int size() const { return size_; }
  /// y before and at the first tick (size n), as built.
  ConstVectorMap initial_value() const { return ConstVectorMap(default_discrete_state().data(), size_); }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  Vector gain_;
  double period_;
  double offset_;
  DiscreteIntegrationMethod method_;
  int size_;
  Vector lower_, upper_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
