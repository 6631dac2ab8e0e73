// DiscreteDerivative: the backward difference of a sampled input (Drake's
// DiscreteDerivative).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None: the output is computed from
//                 the samples at the ticks and held between them (so it
//                 breaks algebraic loops, like Drake's)
//   state:        discrete, 2n + 1 entries: [u(t_k) (n), u(t_{k-1}) (n),
//                 the number of ticks so far, capped at 2]; all zero at first
//   parameters:   size n, period T > 0, offset >= 0,
//                 suppress_initial_transient (default true, as in Drake)
//   equations:    ticks t_k = offset + k*T, k = 0, 1, ...; at t_k the state
//                 becomes [u(t_k), u(t_{k-1})]; on [t_k, t_{k+1}) (at the
//                 tick too, once its events ran):
//                   y = (u(t_k) - u(t_{k-1})) / T,   y = 0 before t_0.
//                 Without suppression u(t_{-1}) = 0, so y on [t_0, t_1) is
//                 u(t_0) / T; with it (the default) y = 0 until u has been
//                 sampled twice, i.e. on [t_0, t_1) too.
//   throws:       size <= 0 or > limits::kMaxVectorSize, period <= 0 or not
//                 finite, offset < 0
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = (u(t_k) - u(t_{k-1})) / T, held on [t_k, t_{k+1}) (ports, state and equations above).
class DiscreteDerivative final : public LeafSystem {
 public:
  /// A backward difference on `size` entries. Throws blockwork::Error for
  /// size <= 0 (or too large), period <= 0 or not finite, or offset < 0.
  DiscreteDerivative(int size, double period, bool suppress_initial_transient = true, double offset = 0.0,
                     std::string name = "derivative");

  /// The sampled input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y, the held difference quotient (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The sample period T [s].
  double period() const { return period_; }
  /// The first tick [s].
  double offset() const { return offset_; }
  /// Whether y stays 0 until u has been sampled twice.
  bool suppress_initial_transient() const { return suppress_; }
  /// The vector size n.
  int size() const { return size_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  int size_;
  double period_;
  bool suppress_;
  double offset_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
