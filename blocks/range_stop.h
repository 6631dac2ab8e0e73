// RangeStop: ends the simulation when an entry of its input leaves a range
// (a study stops a failed case early; Simulink's Stop Simulation and Check
// Static Range blocks in one).
//
//   input ports:  u (size n)
//   output ports: none
//   state:        none
//   parameters:   lower, upper (size n each, lower <= upper entrywise;
//                 -inf / +inf for a one-sided range or no limit)
//   events:       one witness per finite limit, "u<i>_below" (g = u_i − lower_i)
//                 and "u<i>_above" (g = upper_i − u_i), both kFalling: the
//                 simulator locates the exit, and the handler returns
//                 EventStatus::ReachedTermination naming the entry, the
//                 limit and the value; an initialization event does the same
//                 when u(t0) is already outside.
//   feedthrough:  the guards read u (declared, so only u's upstream is
//                 evaluated for them).
//   throws:       empty or mismatched limits, NaN, lower_i > upper_i
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// Ends the simulation when an entry of u leaves [lower, upper] (events above).
class RangeStop final : public LeafSystem {
 public:
  /// Limits per entry (n = lower.size()). Throws blockwork::Error for an
  /// empty `lower`, `upper` of another size, a NaN, or lower_i > upper_i.
  RangeStop(const Vector& lower, const Vector& upper, std::string name = "range_stop");
  /// The same scalar limits on each of `size` entries; throws as above and
  /// for size <= 0.
  RangeStop(double lower, double upper, int size, std::string name = "range_stop");

  /// The watched input u (size n).
  InputPortIndex u() const { return u_; }
  /// The lower limits (-inf: none).
  const Vector& lower() const { return lower_; }
  /// The upper limits (+inf: none).
  const Vector& upper() const { return upper_; }

 private:
  EventStatus CheckInitial(Context& context) const;

  Vector lower_, upper_;
  InputPortIndex u_;
};

}  // namespace blockwork
