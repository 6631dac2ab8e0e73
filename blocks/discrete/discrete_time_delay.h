// DiscreteTimeDelay: delays a sampled input by N periods (Drake's
// DiscreteTimeDelay, Simulink's Delay with a delay length N).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None (the output is the state)
//   state:        discrete, n*(N+1) + 1 entries: [held output (n), a ring
//                 buffer of the last N samples (N slots of n), the slot of
//                 the oldest sample (an integer 0..N-1)]; nothing is
//                 allocated per tick
//   parameters:   size n, period > 0, delay_steps N >= 1, offset >= 0,
//                 initial_history (fixed): empty (zeros), n entries (every
//                 past sample), or n*N entries u(t_{-N}), ..., u(t_{-1}),
//                 oldest first, n each
//   equations:    ticks t_k = offset + k*period, k = 0, 1, ...; at t_k:
//                   held <- oldest sample (u(t_{k-N})),
//                   its slot <- u(t_k), the oldest slot moves on by one
//                 y = held, so on [t_k, t_{k+1}) (at the tick too, once its
//                 events ran): y = u(t_{k-N}), the initial history for k < N;
//                 before t_0: y = u(t_{-N}). N = 1 is a UnitDelay.
//                 A slot index set from outside that is not an integer in
//                 0..N-1 fails the update (EventStatus::Failed, naming it).
//   throws:       size <= 0 or > limits::kMaxVectorSize, N < 1 or n*(N+1)+1 too
//                 large, period <= 0 or not finite, offset < 0, an initial
//                 history of another size or not finite
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y(t) = u(t_{k-N}) on [t_k, t_{k+1}): an N-period delay (ports, state and equations above).
class DiscreteTimeDelay final : public LeafSystem {
 public:
  /// A delay of `delay_steps` periods on `size` entries. Throws
  /// blockwork::Error for a bad size, delay_steps < 1, period <= 0 or not
  /// finite, offset < 0, or an initial history that is not empty, of n or of
  /// n*N entries, or not finite.
  DiscreteTimeDelay(int size, double period, int delay_steps, const Vector& initial_history = Vector(),
                    double offset = 0.0, std::string name = "delay");

  /// The sampled input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the sample of N ticks ago (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The sample period [s].
  double period() const { return period_; }
  /// The first tick [s].
  double offset() const { return offset_; }
  /// The delay N in periods.
  int delay_steps() const { return steps_; }
  /// The vector size n.
  int size() const { return size_; }
  /// The past samples the block starts with, size * delay_steps entries,
  /// oldest first (the full form of the constructor's initial_history).
  ConstVectorMap initial_history() const {
    return ConstVectorMap(default_discrete_state().data() + size_, size_ * steps_);
  }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  EventStatus Update(const Context& context, VectorRef next) const;

  int size_;
  double period_;
  int steps_;
  double offset_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
