// MinMax: the entrywise minimum or maximum of several inputs, or of the
// entries of one input (Simulink's MinMax).
//
//   input ports:  u0, u1, ... (num_inputs >= 1, each of size n)
//   output ports: y, Feedthrough::On({u0, u1, ...}): size n for two inputs
//                 or more (y_i over the inputs' entry i); size 1 for one
//                 input (over its n entries), as Simulink does
//   state:        with zero_crossings: discrete "leader" (one per output
//                 entry): the index of the candidate that is the min/max
//   parameters:   size n (> 0), num_inputs (>= 1), function ("min" or "max");
//                 zero_crossings (fixed, default true): one witness per
//                 output entry with at least two candidates, "y<i>_leader",
//                 g = s (c_leader − best other candidate) with s = +1 for
//                 max and −1 for min: the difference of the two leading
//                 candidates, signed so it is >= 0 while the leader leads
//                 and continuous (the leader changes only at an event).
//                 kFalling: it crosses zero when another candidate takes
//                 the lead, where y's slope jumps; the handler makes that
//                 candidate the leader. (The unsigned difference of the two
//                 largest candidates only touches zero, which a root finder
//                 cannot see.) A per-step publish (also at t0) re-anchors a
//                 leader that no longer leads (the initial one, or after an
//                 input jumped at an event); y never depends on the leader.
//   equation:     y_i = min_k c_k or max_k c_k over the candidates c of entry i
//   throws:       size <= 0, num_inputs < 1 or too many, an unknown
//                 function (listing the valid ones)
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// Which of the two a MinMax computes.
enum class MinMaxFunction {
  kMin,  ///< "min"
  kMax   ///< "max"
};
/// "min" or "max".
std::string to_string(MinMaxFunction function);
/// The function named "min" or "max"; another name throws blockwork::Error
/// naming the block `name` and listing the valid names.
MinMaxFunction MinMaxFunctionFromString(const std::string& function, const std::string& name = "min_max");

/// y = the entrywise min or max of the inputs (ports and equation above).
class MinMax final : public LeafSystem {
 public:
  /// `num_inputs` inputs of `size` entries. Throws blockwork::Error for a
  /// bad size or num_inputs.
  MinMax(MinMaxFunction function, int size, int num_inputs, std::string name = "min_max",
         bool zero_crossings = true);

  /// Input port k (0-based).
  InputPortIndex u(int k) const { return inputs_.at(static_cast<std::size_t>(k)); }
  /// The output y (feeds through from every input).
  OutputPortIndex y() const { return y_; }
  /// Min or max.
  MinMaxFunction function() const { return function_; }
  /// The number of inputs.
  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  /// The size of each input.
  int size() const { return size_; }
  /// Whether the block declares its witnesses on the lead.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;
  // Candidate k of output entry i, times s (+1 max, -1 min): the leader maximizes it.
  double Candidate(const Context& context, int i, int k) const;
  int num_candidates() const;
  // The best candidate of entry i other than `skip` (-1: none skipped), and its value.
  int Best(const Context& context, int i, int skip, double* value) const;
  double LeadGuard(const Context& context, int i) const;
  EventStatus ReanchorLeaders(Context& context) const;

  MinMaxFunction function_;
  double sign_;
  int size_;
  bool zero_crossings_;
  std::vector<InputPortIndex> inputs_;
  OutputPortIndex y_;
};

}  // namespace blockwork
