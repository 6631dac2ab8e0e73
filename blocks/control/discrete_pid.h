// DiscretePid: a sampled PID controller in parallel form with an optional
// derivative filter, output limits and anti-windup (Simulink's Discrete PID
// Controller, parallel form, with its integrator methods).
//
//   input ports:  e (size n), the control error (reference - measurement)
//   output ports: y (size n), Feedthrough::None: computed at the ticks from
//                 the error sampled there and held between them (so it
//                 breaks algebraic loops)
//   state:        discrete, 6n + 1 entries: [y, I, e_{k-1}, v_{k-1}, F,
//                 D_{k-1}] (n each) and 1 once the first tick has run
//   parameters:   kp, ki, kd (size n, finite, any sign), period T > 0,
//                 offset >= 0, method forward_euler (default),
//                 backward_euler or trapezoidal (for the integral and for
//                 the derivative filter), filter_coefficient N (size n,
//                 finite, > 0; N T < 2 with forward_euler, the stable
//                 filters; empty: no filter), limits lower <= upper (size n,
//                 ±inf for none), anti_windup none (default), clamping or
//                 back_calculation with kb (size n, >= 0, given exactly for
//                 back_calculation), initial_integral I_0 (size n, default 0)
//   equations:    ticks t_k = offset + k*T, e_k = e(t_k); y_k is y on
//                 [t_k, t_{k+1}) (at the tick too, once its events ran);
//                 before t_0, y = sat(I_0). The first tick starts at rest:
//                   I_0 given, D_0 = 0 (F_0 = kd e_0, e_{-1} = e_0)
//                 and for k >= 1 the derivative term
//                   no filter:      D_k = kd (e_k - e_{k-1}) / T
//                   forward_euler:  F_k = F_{k-1} + T D_{k-1},  D_k = N (kd e_k - F_k)
//                   backward_euler: D_k = N (kd e_k - F_{k-1}) / (1 + N T),  F_k = F_{k-1} + T D_k
//                   trapezoidal:    D_k = N (kd e_k - F_{k-1} - T D_{k-1}/2) / (1 + N T/2),
//                                   F_k = F_{k-1} + T (D_k + D_{k-1}) / 2
//                 (D = N (kd e - F) with F the method's integral of D: the
//                 method's discretization of kd N s / (s + N)); the integral
//                 term, with v_k the integrator's input at tick k,
//                   forward_euler:  I_k = I_{k-1} + T v_{k-1}
//                   backward_euler: I_k = I_{k-1} + T v_k
//                   trapezoidal:    I_k = I_{k-1} + T (v_k + v_{k-1}) / 2
//                 and u_k = kp e_k + I_k + D_k, y_k = min(max(u_k, lower), upper);
//                 anti_windup none:  v_k = ki e_k
//                   back_calculation: v_k = ki e_k + kb (y_k - u_k), solved
//                     exactly where v_k enters I_k (backward_euler,
//                     trapezoidal: in saturation above, u_k - upper =
//                     (u~ - upper) / (1 + c), c = kb T or kb T/2, u~ the u_k
//                     of v_k = ki e_k; likewise below)
//                   clamping: v_k = 0 when u~ is saturated and ki e_k pushes
//                     it further out (ki e_k (u~ - sat(u~)) > 0), else ki e_k;
//                     u_k is then computed with that v_k.
//   throws:       empty kp, gains or vectors of another size, non-finite
//                 gains, period <= 0, offset < 0, an unknown method or
//                 anti_windup (listing the valid ones), N <= 0 or N T >= 2
//                 with forward_euler, kb < 0, kb without back_calculation
//                 or back_calculation without kb, NaN limits, lower > upper
#pragma once

#include <blockwork/blocks/discrete/discrete_integrator.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// What a DiscretePid does about integrator windup in saturation.
enum class DiscretePidAntiWindup {
  kNone,            ///< "none": the integral goes on
  kClamping,        ///< "clamping": conditional integration
  kBackCalculation  ///< "back_calculation": kb (y - u) joins the integrator's input
};

/// "none", "clamping" or "back_calculation".
const char* to_string(DiscretePidAntiWindup anti_windup);
/// The anti-windup named `text`; any other text throws blockwork::Error in
/// the block_checks form, listing the valid names.
DiscretePidAntiWindup ParseDiscretePidAntiWindup(const std::string& kind, const std::string& name,
                                                 const std::string& text);

/// The fixed options of a DiscretePid.
struct DiscretePidOptions {
  /// The rule for the integral and the derivative filter.
  DiscreteIntegrationMethod method{DiscreteIntegrationMethod::kForwardEuler};
  double offset{0.0};          ///< the first tick [s], >= 0
  Vector filter_coefficient;   ///< N per entry (> 0); empty: an unfiltered difference
  Vector lower;                ///< lower output limits, size n; empty: none (-inf)
  Vector upper;                ///< upper output limits, size n; empty: none (+inf)
  /// The anti-windup scheme (with limits; none by default).
  DiscretePidAntiWindup anti_windup{DiscretePidAntiWindup::kNone};
  Vector kb;                   ///< back-calculation gains (>= 0), for kBackCalculation only
  Vector initial_integral;     ///< I_0, size n; empty: zeros
};

/// A held-output sampled PID (ports, state and the exact recursions above).
class DiscretePid final : public LeafSystem {
 public:
  /// The options type (DiscretePidOptions).
  using Options = DiscretePidOptions;

  /// Gains per entry (n = kp.size()). Throws blockwork::Error for the
  /// parameters listed in the file comment.
  DiscretePid(const Vector& kp, const Vector& ki, const Vector& kd, double period, std::string name = "pid",
              Options options = {});
  /// The same gains on each of `size` entries; throws as above and for size <= 0.
  DiscretePid(double kp, double ki, double kd, int size, double period, std::string name = "pid",
              Options options = {});

  /// The error input e (size n).
  InputPortIndex e() const { return e_; }
  /// The output y, the held saturated control (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The proportional gains.
  const Vector& kp() const { return kp_; }
  /// The integral gains.
  const Vector& ki() const { return ki_; }
  /// The derivative gains.
  const Vector& kd() const { return kd_; }
  /// The filter coefficients N (empty: no filter).
  const Vector& filter_coefficient() const { return n_; }
  /// The back-calculation gains (zeros unless kBackCalculation).
  const Vector& kb() const { return kb_; }
  /// The lower output limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper output limits (+inf: none).
  const Vector& upper() const { return upper_; }
  /// The sample period T [s].
  double period() const { return period_; }
  /// The first tick [s].
  double offset() const { return offset_; }
  /// The rule for the integral and the filter.
  DiscreteIntegrationMethod method() const { return method_; }
  /// The anti-windup scheme.
  DiscretePidAntiWindup anti_windup() const { return anti_windup_; }
  /// The vector size n.
  int size() const { return size_; }
  /// I_0 (size n), as built.
  ConstVectorMap initial_integral() const;
  /// The integral term I_k (the state after the last tick) of `context`
  /// (this block's context or a root context holding it).
  Vector integral(const Context& context) const;

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  int size_;
  Vector kp_, ki_, kd_, n_, kb_, lower_, upper_;
  double period_, offset_;
  DiscreteIntegrationMethod method_;
  DiscretePidAntiWindup anti_windup_;
  InputPortIndex e_;
  OutputPortIndex y_;
};

}  // namespace blockwork
