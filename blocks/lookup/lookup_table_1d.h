// LookupTable1D: piecewise-linear interpolation y = f(u) on a table of
// breakpoints and values, applied to each entry of the input (Simulink's
// 1-D Lookup Table; Drake has no block of its own for it).
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::On({u})
//   state:        none
//   parameters:   breakpoints b_0 < b_1 < ... < b_{K-1} (K >= 2, finite,
//                 strictly increasing), values v_0..v_{K-1} (finite, K of
//                 them), fixed; size n >= 1 (default 1: scalar in, scalar
//                 out; the same table applies to every entry); out_of_range:
//                 kClamp (default) or kExtrapolate; zero_crossings (default on)
//   equation:     for b_j <= u_i <= b_{j+1}:  t = (u_i - b_j) / (b_{j+1} - b_j),
//                   y_i = (1 - t) v_j + t v_{j+1}
//                 (exactly v_j at u_i = b_j); outside [b_0, b_{K-1}]: kClamp
//                 holds v_0 or v_{K-1}, kExtrapolate continues the first or
//                 last segment's line.
//   events:       with zero_crossings, one witness per entry i and breakpoint
//                 where the slope jumps, "u<i>_breakpoint<j>" (g = u_i - b_j,
//                 kBoth; its handler does nothing): every b_j with kClamp, the
//                 interior ones b_1..b_{K-2} with kExtrapolate, so a
//                 variable-step solver lands on each corner. The guards read u
//                 (declared).
//   throws:       fewer than 2 breakpoints, a NaN or infinite breakpoint or
//                 value, breakpoints not strictly increasing, values of
//                 another size, size <= 0, or more than
//                 limits::kMaxVectorSize witnesses (n times the breakpoints)
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// What a lookup table does with an input outside its breakpoints.
enum class LookupOutOfRange {
  kClamp,       ///< holds the value of the nearest end breakpoint
  kExtrapolate  ///< continues the end segment's line
};

/// The fixed options of LookupTable1D and LookupTable2D.
struct LookupTableOptions {
  LookupOutOfRange out_of_range{LookupOutOfRange::kClamp};  ///< outside the breakpoints
  bool zero_crossings{true};  ///< witnesses at the breakpoints, where the slope jumps
};

namespace internal {
/// Where `u` falls on the breakpoints `b` (K >= 2, increasing): the segment
/// [b_j, b_{j+1}] (0 <= j <= K - 2) and t = (u - b_j) / (b_{j+1} - b_j),
/// which `clamp` limits to [0, 1] (else t < 0 or t > 1 outside the range).
struct LookupSegment {
  Eigen::Index j;  ///< the segment
  double t;        ///< the position in it
};
/// The segment and position of `u` on `b` (see LookupSegment). No allocation.
LookupSegment FindLookupSegment(const Vector& b, double u, bool clamp);
/// Checks the breakpoints `param` (K >= 2, finite, strictly increasing);
/// errors start "<kind> '<name>'".
void CheckBreakpoints(const std::string& kind, const std::string& name, const std::string& param,
                      const Vector& b);
}  // namespace internal

/// y_i = f(u_i), f piecewise linear through (b_j, v_j) (ports, equation and events above).
class LookupTable1D final : public LeafSystem {
 public:
  /// The table (breakpoints, values) applied to each of `size` entries.
  /// Throws blockwork::Error for the values listed in lookup_table_1d.h.
  LookupTable1D(const Vector& breakpoints, const Vector& values, std::string name = "lookup_table_1d",
                LookupTableOptions options = {}, int size = 1);

  /// The input u (size n).
  InputPortIndex u() const { return u_; }
  /// The output y (size n; feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The breakpoints b_0 < ... < b_{K-1}.
  const Vector& breakpoints() const { return breakpoints_; }
  /// The values v_0..v_{K-1}.
  const Vector& values() const { return values_; }
  /// What happens outside [b_0, b_{K-1}].
  LookupOutOfRange out_of_range() const { return out_of_range_; }
  /// Whether the breakpoints have witness functions.
  bool zero_crossings() const { return zero_crossings_; }
  /// The number of entries n.
  int size() const { return size_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector breakpoints_, values_;
  LookupOutOfRange out_of_range_;
  bool zero_crossings_;
  int size_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
