// LookupTable2D: bilinear interpolation y = f(u0, u1) on a rectangular grid
// (Simulink's 2-D Lookup Table).
//
//   input ports:  u0 (size 1, along the rows), u1 (size 1, along the columns)
//   output ports: y (size 1), Feedthrough::On({u0, u1})
//   state:        none
//   parameters:   breakpoints0 r_0 < ... < r_{R-1} (R >= 2) and breakpoints1
//                 c_0 < ... < c_{S-1} (S >= 2), finite and strictly
//                 increasing; table T (R x S, finite: T(i, j) = f(r_i, c_j));
//                 out_of_range: kClamp (default: each input is held at its
//                 range) or kExtrapolate (the edge cells' bilinear form
//                 continues); zero_crossings (default on); all fixed
//   equation:     with u0 in [r_i, r_{i+1}], s = (u0 - r_i) / (r_{i+1} - r_i),
//                 u1 in [c_j, c_{j+1}], t = (u1 - c_j) / (c_{j+1} - c_j):
//                   y = (1-s)(1-t) T(i,j) + (1-s) t T(i,j+1)
//                       + s (1-t) T(i+1,j) + s t T(i+1,j+1)
//                 (exactly T(i, j) on a grid point); kClamp limits s and t
//                 to [0, 1].
//   events:       with zero_crossings, one witness per grid line where the
//                 slope can jump, "u0_breakpoint<i>" (g = u0 - r_i) and
//                 "u1_breakpoint<j>" (g = u1 - c_j), kBoth, handlers that do
//                 nothing: every line with kClamp, the interior ones with
//                 kExtrapolate. Each guard reads only its own input (declared).
//   throws:       fewer than 2 breakpoints on an axis, a NaN or infinite
//                 breakpoint or table entry, breakpoints not strictly
//                 increasing, a table of another shape
#pragma once

#include <blockwork/blocks/lookup/lookup_table_1d.h>

#include <string>

namespace blockwork {

/// y = f(u0, u1), bilinear on the grid breakpoints0 x breakpoints1 (ports, equation and events above).
class LookupTable2D final : public LeafSystem {
 public:
  /// The table T (rows: breakpoints0, columns: breakpoints1). Throws
  /// blockwork::Error for the values listed in lookup_table_2d.h.
  LookupTable2D(const Vector& breakpoints0, const Vector& breakpoints1, const Matrix& table,
                std::string name = "lookup_table_2d", LookupTableOptions options = {});

  /// The first input u0 (size 1), along the table's rows.
  InputPortIndex u0() const { return u0_; }
  /// The second input u1 (size 1), along the table's columns.
  InputPortIndex u1() const { return u1_; }
  /// The output y (size 1; feeds through from u0 and u1).
  OutputPortIndex y() const { return y_; }
  /// The row breakpoints r_0 < ... < r_{R-1}.
  const Vector& breakpoints0() const { return breakpoints0_; }
  /// The column breakpoints c_0 < ... < c_{S-1}.
  const Vector& breakpoints1() const { return breakpoints1_; }
  /// The table T (R x S).
  const Matrix& table() const { return table_; }
  /// What happens outside the grid.
  LookupOutOfRange out_of_range() const { return out_of_range_; }
  /// Whether the grid lines have witness functions.
  bool zero_crossings() const { return zero_crossings_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  Vector breakpoints0_, breakpoints1_;
  Matrix table_;
  LookupOutOfRange out_of_range_;
  bool zero_crossings_;
  InputPortIndex u0_, u1_;
  OutputPortIndex y_;
};

}  // namespace blockwork
