// RateLimiter: follows its input like a first-order lag, but no faster than
// a rising and a falling rate (the continuous form of Simulink's Rate
// Limiter).
//
//   input ports:  u (size n)
//   output ports: y (size n), a view of the state (no feedthrough)
//   state:        continuous y (size n), default initial_value (zeros)
//   parameters:   rising_rate, falling_rate (size n, > 0, finite),
//                 tau (size n, > 0, finite): the time constant of the
//                 approach once the rate limit no longer binds;
//                 initial_value (size n, finite);
//                 zero_crossings (fixed, default true): witnesses
//                 "y<i>_rising" (g = (u_i − y_i)/tau_i − rising_rate_i) and
//                 "y<i>_falling" (g = (u_i − y_i)/tau_i + falling_rate_i),
//                 kBoth, handlers that do nothing: the solver lands where
//                 dy/dt's slope jumps (entering or leaving a rate limit)
//   equation:     dy_i/dt = clamp((u_i − y_i)/tau_i, −falling_rate_i, rising_rate_i)
//   throws:       empty or mismatched sizes, a rate or tau <= 0 or not
//                 finite, an initial value not finite or of another size
//
// Why continuous: Simulink's rate limiter bounds the change per solver step
// (its output depends on the step sizes of a variable-step solver), and a
// sampled one needs a period. This one is an ODE with a Lipschitz right-hand
// side: the solver integrates it to its tolerances, and tau → 0 approaches
// the ideal limiter (a step input gives a ramp at the rate, then an
// exponential approach with time constant tau).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// The fixed options of a RateLimiter.
struct RateLimiterOptions {
  Vector initial_value;        ///< y(t0), size n; empty: zeros
  bool zero_crossings{true};  ///< declare the witnesses on the rate limits
};

/// dy/dt = clamp((u − y)/tau, −falling_rate, rising_rate) (ports and equation above).
class RateLimiter final : public LeafSystem {
 public:
  /// The options type (RateLimiterOptions).
  using Options = RateLimiterOptions;

  /// One limiter per entry (n = rising_rate.size()). Throws blockwork::Error
  /// for an empty `rising_rate`, sizes that differ, an entry <= 0 or not
  /// finite, or a bad initial value.
  RateLimiter(const Vector& rising_rate, const Vector& falling_rate, const Vector& tau,
              std::string name = "rate_limiter", Options options = {});
  /// The same scalars on each of `size` entries; throws as above and for size <= 0.
  RateLimiter(double rising_rate, double falling_rate, double tau, int size, std::string name = "rate_limiter",
              Options options = {});

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the state (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The largest rates of rise.
  const Vector& rising_rate() const { return rising_; }
  /// The largest rates of fall (positive numbers).
  const Vector& falling_rate() const { return falling_; }
  /// The time constants of the unlimited approach.
  const Vector& tau() const { return tau_; }
  /// Whether the block declares its witnesses on the rate limits.
  bool zero_crossings() const { return zero_crossings_; }
  /// The default y(t0) (size n), as built.
  const Vector& initial_value() const { return default_continuous_state(); }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  Vector rising_, falling_, tau_;
  bool zero_crossings_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
