// PulseGenerator: a periodic rectangular pulse train (Simulink's time-based
// Pulse Generator).
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None; the held discrete state
//   state:        discrete x (size n): the current level of each entry,
//                 amplitude_i (high) or 0 (low)
//   parameters:   per entry i (size n each): amplitude (finite, any sign),
//                 period > 0, pulse_width in (0, 1) (the fraction of the
//                 period the pulse is high, not a percentage), phase_delay
//                 >= 0 (the first rising edge) [s]
//   equations:    rising edges  r_ik = phase_delay_i + k * period_i,
//                 falling edges f_ik = (phase_delay_i + pulse_width_i *
//                                       period_i) + k * period_i, k = 0, 1, ...
//                 y_i = amplitude_i for r_ik <= t < f_ik, else 0 (so 0
//                 before phase_delay_i)
//   events:       a periodic discrete update at every edge sets the level
//                 (entries with equal timing share one update); an
//                 initialization event sets the level of the start time
//   throws:       empty or mismatched vectors, non-finite entries, period
//                 <= 0, pulse_width outside (0, 1), phase_delay < 0, a falling
//                 edge that rounds onto a rising one
//
// Why discrete updates and not time breakpoints: a pulse train has
// infinitely many edges, and time breakpoints are a finite list. The
// simulator lands exactly on every periodic update time (computed as offset
// + k * period, never accumulated), so it stops at every edge, however long
// the run. Between edges the output is constant, including at the end of
// the step that reaches an edge: the integrator never sees the jump inside
// a step (the level changes after the step, in the update).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// A rectangular pulse train: y_i = amplitude_i during the first pulse_width_i
/// of each period, else 0 (ports, state and equations above).
class PulseGenerator final : public LeafSystem {
 public:
  /// Per-entry parameters (n = amplitude.size()). Throws blockwork::Error for
  /// an empty `amplitude`, another parameter of another size, or a bad
  /// value (see the file comment).
  PulseGenerator(const Vector& amplitude, const Vector& period, const Vector& pulse_width,
                 const Vector& phase_delay, std::string name = "pulse");
  /// The same scalars on each of `size` entries (defaults: 1 for the first
  /// half of each second); throws as above and for size <= 0.
  explicit PulseGenerator(double amplitude = 1.0, double period = 1.0, double pulse_width = 0.5,
                          double phase_delay = 0.0, int size = 1, std::string name = "pulse");

  /// The output y, the held level (no inputs).
  OutputPortIndex y() const { return y_; }
  /// The output size n.
  int size() const { return static_cast<int>(amplitude_.size()); }
  /// The high levels.
  const Vector& amplitude() const { return amplitude_; }
  /// The periods [s].
  const Vector& period() const { return period_; }
  /// The fractions of each period the pulse is high, in (0, 1).
  const Vector& pulse_width() const { return pulse_width_; }
  /// The first rising edges [s].
  const Vector& phase_delay() const { return phase_delay_; }
  /// The offsets of the falling edges, phase_delay + pulse_width * period
  /// (the falling edges are falling_offset + k * period) [s].
  const Vector& falling_offset() const { return falling_offset_; }
  /// The output by definition at time t (for tests and plots; allocates):
  /// what the simulator holds from t on.
  Vector ValueAt(double t) const;

 private:
  /// Entries sharing one edge timing, and the level they get there.
  struct EdgeGroup {
    std::vector<int> entries;
    bool rising;
  };
  void DeclareEdges(bool rising);
  bool High(int i, double t) const;
  void WriteLevels(double t, VectorRef x) const;
  void CalcY(const Context& context, VectorRef y) const;

  Vector amplitude_, period_, pulse_width_, phase_delay_, falling_offset_;
  std::vector<EdgeGroup> groups_;
  OutputPortIndex y_;
};

}  // namespace blockwork
