// TrajectorySource: a source that interpolates values given at knot times.
//
//   input ports:  none
//   output ports: y, ydot, yddot (size n each), Feedthrough::None: the
//                 interpolant and its first and second time derivatives
//   state:        none
//   parameters:   knots t_0 < t_1 < ... < t_m (m + 1 >= 2 finite times);
//                 values, an n x (m + 1) matrix (column j: the value at t_j;
//                 in the registry {n, m + 1, row-major data}, one row per
//                 output entry); interpolation linear, cubic or pchip; for
//                 cubic, the end condition not_a_knot, clamped (with the
//                 end slopes start_slope, end_slope, size n each) or natural
//   equations:    on [t_j, t_j+1), per entry, a polynomial p_j of degree 1
//                 (linear) or 3 (cubic, pchip) with p_j(t_j) = values(:, j),
//                 p_j(t_j+1) = values(:, j + 1):
//                   linear: the chord;
//                   cubic:  the C2 cubic spline; its knot slopes solve a
//                           tridiagonal system (partial pivoting) at
//                           construction. not_a_knot: p''' continuous at
//                           t_1 and t_m-1 (3 knots: the parabola through
//                           them; 2 knots: the chord); clamped: p'(t_0) =
//                           start_slope, p'(t_m) = end_slope; natural:
//                           p''(t_0) = p''(t_m) = 0;
//                   pchip:  the C1 monotone piecewise cubic Hermite
//                           interpolant of Fritsch and Carlson, with the
//                           slopes of MATLAB's pchip and SciPy's
//                           PchipInterpolator: 0 where the data has a local
//                           extremum, else the weighted harmonic mean of the
//                           neighbouring secants (Fritsch and Butland); at
//                           the ends the shape-preserving three-point
//                           formula (2 knots: the chord).
//                 y = p_j(t), ydot = p_j'(t), yddot = p_j''(t) for t in
//                 [t_j, t_j+1) (right-continuous at the knots: at t_j the
//                 piece that starts there);
//                 outside [t_0, t_m): y holds the end value (values(:, 0)
//                 before t_0, values(:, m) from t_m on), ydot = yddot = 0
//                 (no extrapolation).
//   events:       every knot is a time breakpoint: the simulator stops there
//                 and restarts the integrator
//   throws:       fewer than 2 knots, knots not finite or not strictly
//                 increasing, values with another column count than knots,
//                 no rows or non-finite entries, end slopes of the wrong
//                 size or given without the clamped cubic, knots so close
//                 that the slopes overflow
//
// Evaluation finds the piece by binary search and evaluates stored
// polynomial coefficients: no allocation.
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// y(t) interpolating values at knots, with ydot and yddot (ports and equations above).
class TrajectorySource final : public LeafSystem {
 public:
  /// How the knots are joined.
  enum class Interpolation {
    kLinear,  ///< the chord between neighbouring knots (C0)
    kCubic,   ///< the cubic spline (C2), with an EndCondition
    kPchip    ///< the monotone piecewise cubic Hermite interpolant (C1)
  };
  /// The two extra conditions of the cubic spline.
  enum class EndCondition {
    kNotAKnot,  ///< third derivative continuous at the second and the last but one knot
    kClamped,   ///< given first derivatives at both ends (Options::start_slope, end_slope)
    kNatural    ///< second derivative 0 at both ends
  };
  /// The interpolation and, for the cubic spline, its end condition.
  struct Options {
    Interpolation interpolation{Interpolation::kLinear};  ///< the interpolant
    EndCondition end_condition{EndCondition::kNotAKnot};  ///< the cubic's end condition
    Vector start_slope{};  ///< dy/dt at t_0 (size n), for the clamped cubic only; else empty
    Vector end_slope{};    ///< dy/dt at t_m (size n), for the clamped cubic only; else empty
  };

  /// Interpolates `values` (n x (m + 1), one column per knot) at `knots`
  /// (m + 1). Throws blockwork::Error for any of the bad parameters the file
  /// comment lists, naming the parameter.
  TrajectorySource(const Vector& knots, const Matrix& values, Options options, std::string name = "trajectory");
  /// Linear interpolation; throws as above.
  TrajectorySource(const Vector& knots, const Matrix& values, std::string name = "trajectory");

  /// The output y, the interpolant.
  OutputPortIndex y() const { return y_; }
  /// The output dy/dt (0 outside [t_0, t_m)).
  OutputPortIndex ydot() const { return ydot_; }
  /// The output d2y/dt2 (0 outside [t_0, t_m); 0 inside for linear).
  OutputPortIndex yddot() const { return yddot_; }
  /// The output size n.
  int size() const { return static_cast<int>(values_.rows()); }
  /// The knot times t_0 < ... < t_m.
  const std::vector<double>& knots() const { return knots_; }
  /// The values at the knots, n x (m + 1).
  const Matrix& values() const { return values_; }
  /// The interpolant.
  Interpolation interpolation() const { return options_.interpolation; }
  /// The cubic's end condition (not used by linear and pchip).
  EndCondition end_condition() const { return options_.end_condition; }
  /// The clamped cubic's dy/dt at t_0 (size n); empty otherwise.
  const Vector& start_slope() const { return options_.start_slope; }
  /// The clamped cubic's dy/dt at t_m (size n); empty otherwise.
  const Vector& end_slope() const { return options_.end_slope; }
  /// The slopes dy/dt at the knots, n x (m + 1), of the cubic and pchip
  /// interpolants (at an inner knot both pieces have it); for linear, the
  /// slope of the piece that starts at each knot, and 0 at t_m.
  const Matrix& knot_slopes() const { return slopes_; }

  /// "linear", "cubic" or "pchip".
  static const char* to_string(Interpolation interpolation);
  /// "not_a_knot", "clamped" or "natural".
  static const char* to_string(EndCondition end_condition);

 private:
  void ComputeSlopes();
  /// The piece j with t_j <= t < t_j+1, or -1 before t_0 and m from t_m on.
  int Piece(double t) const;
  void CalcY(const Context& context, VectorRef y) const;
  void CalcYdot(const Context& context, VectorRef ydot) const;
  void CalcYddot(const Context& context, VectorRef yddot) const;

  std::vector<double> knots_;
  Matrix values_;
  Options options_;
  Matrix slopes_;          // n x (m + 1)
  Matrix c1_, c2_, c3_;    // n x m: p_j(t) = values_(:, j) + c1 s + c2 s^2 + c3 s^3, s = t - t_j
  OutputPortIndex y_, ydot_, yddot_;
};

}  // namespace blockwork
