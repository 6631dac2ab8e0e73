// The Zeno guard's bookkeeping (docs/simulator.md, "Zeno guard"): per
// witness, the crossings located since Initialize, and the verdict of the
// accumulation check on each new one; and the messages of both checks.
// Allocates only when constructed. Internal.
#pragma once

#include <string>
#include <vector>

namespace blockwork::internal {

class ZenoGuard {
 public:
  /// A crossing just recorded.
  struct Crossing {
    long count;       ///< crossings of this witness since Initialize, this one included
    bool first;       ///< the witness's first crossing
    double interval;  ///< since the previous crossing (the first: since t0)
    double previous;  ///< the interval before that
    double tau;       ///< the accumulation threshold, relative_interval * (t - t0)
    bool accumulates; ///< three crossings with both intervals below tau, not at a steady rate
  };

  /// `relative_interval`: SimulatorConfig::zeno_relative_interval (0: the
  /// accumulation check is off).
  ZenoGuard(int num_witnesses, double relative_interval);
  /// Forgets every crossing; t0 is the time of Initialize.
  void Reset(double t0);
  /// Records a crossing of witness j at t and judges it.
  Crossing Record(int j, double t);

  /// "… fired 3 times within …": `who` names the witness and its block.
  std::string AccumulationMessage(const std::string& who, const Crossing& c, double t) const;
  /// "… reported a falling crossing …, but its guard is rising there …";
  /// `rate` is the guard's rate along the trajectory at the root.
  std::string DirectionMessage(const std::string& who, const Crossing& c, double t, bool falling, double rate) const;

 private:
  struct History {
    long count{0};
    double last{0.0};
    double previous_interval{0.0};
    int short_run{0};  // consecutive intervals below tau
    // Times of crossings kWindow * m (newer) and kWindow * (m - 1) (older),
    // m = count / kWindow: from the older one on, the last kWindow to
    // 2 kWindow crossings, whose mean interval tells a steady rate from an
    // accumulation.
    double mark_new{0.0}, mark_old{0.0};
  };
  static constexpr long kWindow = 1000;
  static constexpr double kSteadyFraction = 0.9;
  std::vector<History> history_;
  double relative_interval_;
  double t0_{0.0};
};

}  // namespace blockwork::internal
