#include <blockwork/blocks/sources/trajectory_source.h>

#include <blockwork/blocks/block_library.h>

#include "blocks/block_test_util.h"
#include "blocks_sources/source_run.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;
using Interpolation = TrajectorySource::Interpolation;
using EndCondition = TrajectorySource::EndCondition;
using Options = TrajectorySource::Options;

Vector At(const TrajectorySource& s, OutputPortIndex port, double t) {
  auto ctx = s.CreateDefaultContext();
  ctx->SetTime(t);
  return s.get_output_port(port).Eval(*ctx);
}
double Y(const TrajectorySource& s, double t, int i = 0) { return At(s, s.y(), t)[i]; }
double Yd(const TrajectorySource& s, double t, int i = 0) { return At(s, s.ydot(), t)[i]; }
double Ydd(const TrajectorySource& s, double t, int i = 0) { return At(s, s.yddot(), t)[i]; }
double Before(double t) { return std::nextafter(t, -INFINITY); }

Options Cubic(EndCondition end, Vector start_slope = {}, Vector end_slope = {}) {
  Options o;
  o.interpolation = Interpolation::kCubic;
  o.end_condition = end;
  o.start_slope = std::move(start_slope);
  o.end_slope = std::move(end_slope);
  return o;
}
Options Pchip() {
  Options o;
  o.interpolation = Interpolation::kPchip;
  return o;
}

// One row of values: f at the knots.
Matrix Sampled(const Vector& knots, const std::function<double(double)>& f) {
  Matrix values(1, knots.size());
  for (Eigen::Index j = 0; j < knots.size(); ++j) values(0, j) = f(knots[j]);
  return values;
}

TEST(TrajectorySource, LinearJoinsTheKnotsWithChordsAndHoldsTheEnds) {
  const Vector knots = Vec({0.5, 1.0, 3.0});
  Matrix values(2, 3);
  values << 1.0, 2.0, -2.0,  //
      0.0, 10.0, 10.0;
  TrajectorySource s(knots, values, "traj");
  EXPECT_EQ(s.size(), 2);
  EXPECT_EQ(s.num_input_ports(), 0);
  ASSERT_EQ(s.num_output_ports(), 3);
  EXPECT_EQ(s.get_output_port(s.y()).name(), "y");
  EXPECT_EQ(s.get_output_port(s.ydot()).name(), "ydot");
  EXPECT_EQ(s.get_output_port(s.yddot()).name(), "yddot");
  for (OutputPortIndex port : {s.y(), s.ydot(), s.yddot()}) EXPECT_TRUE(s.get_output_port(port).feedthrough().empty());
  EXPECT_EQ(s.interpolation(), Interpolation::kLinear);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(At(s, s.y(), knots[j]), values.col(j)) << j;  // exact at the knots
  EXPECT_EQ(At(s, s.y(), 0.75), Vec({1.5, 5.0}));
  EXPECT_EQ(At(s, s.y(), 2.0), Vec({0.0, 10.0}));
  EXPECT_EQ(At(s, s.ydot(), 0.75), Vec({2.0, 20.0}));
  EXPECT_EQ(At(s, s.ydot(), 1.0), Vec({-2.0, 0.0}));  // right-continuous: the piece that starts at the knot
  EXPECT_EQ(At(s, s.ydot(), Before(1.0)), Vec({2.0, 20.0}));
  EXPECT_EQ(At(s, s.yddot(), 2.0), Vec({0.0, 0.0}));
  // Outside [t_0, t_m): the end values held, no slope.
  EXPECT_EQ(At(s, s.y(), -100.0), values.col(0));
  EXPECT_EQ(At(s, s.y(), Before(0.5)), values.col(0));
  EXPECT_EQ(At(s, s.y(), 3.0), values.col(2));
  EXPECT_EQ(At(s, s.y(), 1e9), values.col(2));
  for (double t : {-1.0, 3.0, 50.0}) {
    EXPECT_EQ(At(s, s.ydot(), t), Vec({0.0, 0.0})) << t;
    EXPECT_EQ(At(s, s.yddot(), t), Vec({0.0, 0.0})) << t;
  }
  EXPECT_EQ(s.time_breakpoints(), (std::vector<double>{0.5, 1.0, 3.0}));
}

TEST(TrajectorySource, EveryMethodReproducesLinearData) {
  const Vector knots = Vec({-1.0, -0.3, 0.4, 2.0, 2.5, 4.0});
  auto line = [](double t) { return 2.0 - 1.5 * t; };
  const Matrix values = Sampled(knots, line);
  const Vector slope = Vec({-1.5});
  const std::vector<std::pair<const char*, Options>> methods = {
      {"linear", Options{}},
      {"not_a_knot", Cubic(EndCondition::kNotAKnot)},
      {"clamped", Cubic(EndCondition::kClamped, slope, slope)},
      {"natural", Cubic(EndCondition::kNatural)},
      {"pchip", Pchip()}};
  for (const auto& [label, options] : methods) {
    TrajectorySource s(knots, values, options, "s");
    for (double t = -1.0; t < 4.0; t += 0.0625) {
      EXPECT_NEAR(Y(s, t), line(t), 1e-13) << label << " t = " << t;
      EXPECT_NEAR(Yd(s, t), -1.5, 1e-12) << label << " t = " << t;
      EXPECT_NEAR(Ydd(s, t), 0.0, 1e-11) << label << " t = " << t;
    }
  }
}

// p(t) = 1 - 2 t + 0.5 t^2 + 0.75 t^3 on nonuniform knots.
double P(double t) { return 1.0 - 2.0 * t + 0.5 * t * t + 0.75 * t * t * t; }
double Pd(double t) { return -2.0 + t + 2.25 * t * t; }
double Pdd(double t) { return 1.0 + 4.5 * t; }

void ExpectReproducesP(const TrajectorySource& s, const Vector& knots, const std::string& label) {
  const double t0 = knots[0], tm = knots[knots.size() - 1];
  for (int k = 0; k <= 200; ++k) {
    const double t = k == 200 ? Before(tm) : t0 + (tm - t0) * k / 200.0;
    EXPECT_NEAR(Y(s, t), P(t), 1e-12) << label << " t = " << t;
    EXPECT_NEAR(Yd(s, t), Pd(t), 1e-11) << label << " t = " << t;
    EXPECT_NEAR(Ydd(s, t), Pdd(t), 1e-10) << label << " t = " << t;
  }
}

TEST(TrajectorySource, NotAKnotAndClampedReproduceACubicPolynomial) {
  const Vector knots = Vec({-1.0, -0.2, 0.3, 1.1, 1.5, 2.0});
  const Matrix values = Sampled(knots, P);
  ExpectReproducesP(TrajectorySource(knots, values, Cubic(EndCondition::kNotAKnot), "s"), knots, "not_a_knot");
  const Options clamped = Cubic(EndCondition::kClamped, Vec({Pd(-1.0)}), Vec({Pd(2.0)}));
  ExpectReproducesP(TrajectorySource(knots, values, clamped, "s"), knots, "clamped");
  // Four knots (the smallest general not-a-knot system) and two (clamped: the cubic Hermite piece).
  const Vector four = Vec({-1.0, 0.1, 0.7, 2.0});
  ExpectReproducesP(TrajectorySource(four, Sampled(four, P), Cubic(EndCondition::kNotAKnot), "s"), four, "four");
  const Vector two = Vec({-1.0, 2.0});
  ExpectReproducesP(TrajectorySource(two, Sampled(two, P), clamped, "s"), two, "two clamped");
  // Very uneven knots: the elimination swaps rows (partial pivoting) where a long interval follows short ones.
  const Vector uneven = Vec({-1.0, -0.9, -0.85, -0.8, 1.5, 1.55, 2.0});
  ExpectReproducesP(TrajectorySource(uneven, Sampled(uneven, P), Cubic(EndCondition::kNotAKnot), "s"), uneven,
                    "uneven not_a_knot");
  ExpectReproducesP(TrajectorySource(uneven, Sampled(uneven, P), clamped, "s"), uneven, "uneven clamped");
  // The natural spline's p'' = 0 at the ends is not this cubic's, so it differs.
  TrajectorySource natural(knots, values, Cubic(EndCondition::kNatural), "s");
  EXPECT_GT(std::abs(Y(natural, -0.6) - P(-0.6)), 1e-3);
  EXPECT_NEAR(Ydd(natural, -1.0), 0.0, 1e-12);
  EXPECT_NEAR(Ydd(natural, Before(2.0)), 0.0, 1e-9);
}

TEST(TrajectorySource, NotAKnotOnThreeKnotsIsTheParabola) {
  auto q = [](double t) { return 3.0 - t + 2.0 * t * t; };
  const Vector knots = Vec({0.0, 0.25, 1.0});
  TrajectorySource s(knots, Sampled(knots, q), Cubic(EndCondition::kNotAKnot), "s");
  for (double t = 0.0; t < 1.0; t += 1.0 / 64) {
    EXPECT_NEAR(Y(s, t), q(t), 1e-14) << t;
    EXPECT_NEAR(Yd(s, t), -1.0 + 4.0 * t, 1e-13) << t;
    EXPECT_NEAR(Ydd(s, t), 4.0, 1e-12) << t;
  }
}

TEST(TrajectorySource, NaturalSplineMatchesItsClosedForm) {
  // Knots 0, 1, 2, values 0, 1, 0: moments M = (0, -3, 0), slopes (1.5, 0, -1.5), y = 1.5 s - 0.5 s^3 on [0, 1].
  TrajectorySource s(Vec({0.0, 1.0, 2.0}), Sampled(Vec({0.0, 1.0, 2.0}), [](double t) { return t == 1.0 ? 1.0 : 0.0; }),
                     Cubic(EndCondition::kNatural), "s");
  EXPECT_NEAR(s.knot_slopes()(0, 0), 1.5, 1e-15);
  EXPECT_NEAR(s.knot_slopes()(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(s.knot_slopes()(0, 2), -1.5, 1e-15);
  EXPECT_NEAR(Y(s, 0.5), 0.6875, 1e-15);
  EXPECT_NEAR(Y(s, 1.5), 0.6875, 1e-15);
  EXPECT_NEAR(Ydd(s, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(Ydd(s, 1.0), -3.0, 1e-14);
  EXPECT_NEAR(Ydd(s, Before(1.0)), -3.0, 1e-14);
}

TEST(TrajectorySource, CubicSplineIsTwiceContinuouslyDifferentiable) {
  const Vector knots = Vec({0.0, 0.3, 0.35, 1.2, 2.0, 2.1, 3.0});
  Matrix values(2, 7);
  values << 1.0, -2.0, 0.5, 4.0, 3.0, 3.5, -1.0,  //
      0.0, 0.1, 0.3, 0.2, -0.4, 5.0, 2.0;
  for (const Options& o : {Cubic(EndCondition::kNotAKnot), Cubic(EndCondition::kNatural),
                           Cubic(EndCondition::kClamped, Vec({1.0, -2.0}), Vec({0.0, 3.0}))}) {
    TrajectorySource s(knots, values, o, "s");
    const std::string label = TrajectorySource::to_string(o.end_condition);
    for (int j = 1; j + 1 < knots.size(); ++j) {
      const double t = knots[j];
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(Y(s, Before(t), i), values(i, j), 1e-12) << label;
        EXPECT_NEAR(Yd(s, Before(t), i), Yd(s, t, i), 1e-9) << label << " knot " << j;
        EXPECT_NEAR(Ydd(s, Before(t), i), Ydd(s, t, i), 1e-7) << label << " knot " << j;
      }
    }
    if (o.end_condition == EndCondition::kClamped) {
      EXPECT_EQ(At(s, s.ydot(), 0.0), Vec({1.0, -2.0}));
      EXPECT_NEAR(Yd(s, Before(3.0), 0), 0.0, 1e-9);
      EXPECT_NEAR(Yd(s, Before(3.0), 1), 3.0, 1e-9);
    }
    if (o.end_condition == EndCondition::kNotAKnot) {  // p''' continuous at t_1 and t_m-1
      auto third = [&](int piece, int i) {
        return (Ydd(s, Before(knots[piece + 1]), i) - Ydd(s, knots[piece], i)) / (knots[piece + 1] - knots[piece]);
      };
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(third(0, i), third(1, i), 1e-6 * std::abs(third(0, i)) + 1e-6);
        EXPECT_NEAR(third(4, i), third(5, i), 1e-6 * std::abs(third(4, i)) + 1e-6);
        EXPECT_GT(std::abs(third(1, i) - third(2, i)), 1e-3);  // elsewhere it jumps
      }
    }
  }
}

TEST(TrajectorySource, DerivativesMatchFiniteDifferencesOfTheOutput) {
  const Vector knots = Vec({0.0, 0.5, 1.25, 2.0, 3.5});
  const Matrix values = Sampled(knots, [](double t) { return std::sin(2.0 * t) + 0.3 * t; });
  for (const Options& o : {Options{}, Cubic(EndCondition::kNotAKnot), Pchip()}) {
    TrajectorySource s(knots, values, o, "s");
    const double h = 1e-6;
    for (double t : {0.2, 0.7, 1.0, 1.6, 2.9}) {
      const char* label = TrajectorySource::to_string(o.interpolation);
      EXPECT_NEAR((Y(s, t + h) - Y(s, t - h)) / (2 * h), Yd(s, t), 1e-8) << label << " t = " << t;
      EXPECT_NEAR((Yd(s, t + h) - Yd(s, t - h)) / (2 * h), Ydd(s, t), 1e-7) << label << " t = " << t;
    }
  }
}

TEST(TrajectorySource, PchipSlopesAreFritschCarlsonsByHand) {
  // h = (1, 2, 1), secants (1, 0.25, 2). Inner slopes: (w1 + w2) / (w1 / del_k-1 + w2 / del_k) with
  // w1 = 2 h_k + h_k-1, w2 = h_k + 2 h_k-1: 9 / (5 + 16) = 3/7 and 9 / (16 + 2.5) = 18/37. Ends:
  // ((2 h_0 + h_1) del_0 - h_0 del_1) / (h_0 + h_1) = (4 - 0.25) / 3 = 5/4, and (8 - 0.25) / 3 = 31/12.
  const Vector knots = Vec({0.0, 1.0, 3.0, 4.0});
  Matrix values(2, 4);
  values << 0.0, 1.0, 1.5, 3.5,  //
      0.0, 1.0, -4.0, 1.0;  // secants (1, -2.5, 5): extrema at t_1 and t_2, slope 0 there
  TrajectorySource s(knots, values, Pchip(), "s");
  const Vector row0 = Vec({5.0 / 4.0, 3.0 / 7.0, 18.0 / 37.0, 31.0 / 12.0});
  // Second row: start ((2 + 2) 1 + 2.5) / 3 = 13/6 (< 3 del_0 = 3: kept); end ((2 + 2) 5 + 2.5) / 3 = 15/2 (< 15).
  const Vector row1 = Vec({13.0 / 6.0, 0.0, 0.0, 7.5});
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(s.knot_slopes()(0, j), row0[j], 1e-15) << j;
    EXPECT_NEAR(s.knot_slopes()(1, j), row1[j], 1e-15) << j;
  }
  for (int j = 0; j < 3; ++j) {  // ydot at a knot is the slope there (the piece that starts at it)
    EXPECT_NEAR(Yd(s, knots[j], 0), row0[j], 1e-15) << j;
    EXPECT_NEAR(Yd(s, knots[j], 1), row1[j], 1e-15) << j;
  }
  EXPECT_NEAR(Yd(s, Before(4.0), 0), row0[3], 1e-12);
  // Entrywise: each row alone gives the same interpolant.
  for (int i = 0; i < 2; ++i) {
    TrajectorySource alone(knots, values.row(i), Pchip(), "s");
    for (double t = 0.0; t < 4.0; t += 0.1) EXPECT_EQ(Y(alone, t), Y(s, t, i)) << i << " " << t;
  }
  // The end clips. Secants (1, 4, 1): the start formula gives (3 - 4) / 2 = -1/2, against del_0 = 1: 0 (and
  // likewise at the end). Secants (1, -5): (3 + 5) / 2 = 4 > 3 del_0, where the data turns: 3 del_0 = 3.
  TrajectorySource flat_end(Vec({0, 1, 2, 3}), (Matrix(1, 4) << 0, 1, 5, 6).finished(), Pchip(), "s");
  EXPECT_EQ(flat_end.knot_slopes()(0, 0), 0.0);
  EXPECT_EQ(flat_end.knot_slopes()(0, 3), 0.0);
  EXPECT_NEAR(flat_end.knot_slopes()(0, 1), 6.0 / (3.0 + 0.75), 1e-15);
  TrajectorySource clipped(Vec({0, 1, 2}), (Matrix(1, 3) << 0, 1, -4).finished(), Pchip(), "s");
  EXPECT_EQ(clipped.knot_slopes()(0, 0), 3.0);
  EXPECT_EQ(clipped.knot_slopes()(0, 1), 0.0);
}

TEST(TrajectorySource, PchipIsMonotoneWhereTheCubicSplineOvershoots) {
  const Vector knots = Vec({0.0, 1.0, 2.0, 2.5, 3.0, 4.5, 5.0});
  Matrix values(2, 7);
  values << 0.0, 0.0, 0.1, 1.0, 1.0, 1.0, 3.0,  // non-decreasing
      5.0, 4.0, 4.0, 1.0, 0.5, 0.4, 0.0;        // non-increasing
  TrajectorySource pchip(knots, values, Pchip(), "s");
  TrajectorySource spline(knots, values, Cubic(EndCondition::kNotAKnot), "s");
  Vector last = At(pchip, pchip.y(), 0.0);
  double spline_violation = 0.0;
  Vector spline_last = At(spline, spline.y(), 0.0);
  for (int k = 1; k <= 5000; ++k) {
    const double t = 5.0 * k / 5000.0;
    const Vector y = At(pchip, pchip.y(), t);
    ASSERT_GE(y[0], last[0] - 1e-15) << t;
    ASSERT_LE(y[1], last[1] + 1e-15) << t;
    ASSERT_GE(At(pchip, pchip.ydot(), t)[0], -1e-15) << t;
    ASSERT_LE(At(pchip, pchip.ydot(), t)[1], 1e-15) << t;
    last = y;
    const Vector z = At(spline, spline.y(), t);
    spline_violation = std::max({spline_violation, spline_last[0] - z[0], z[1] - spline_last[1]});
    spline_last = z;
  }
  EXPECT_GT(spline_violation, 1e-3);  // so the check above can fail
}

TEST(TrajectorySource, TheSolverLandsOnEveryKnot) {
  const Vector knots = Vec({0.1, 0.37, 0.52, 0.9, 1.33, 1.71});
  const Matrix values = Sampled(knots, [](double t) { return std::cos(3.0 * t); });
  for (const Options& o : {Options{}, Cubic(EndCondition::kNatural), Pchip()}) {
    auto run = source_test::IntegrateSource(std::make_unique<TrajectorySource>(knots, values, o, "s"),
                                            OutputPortIndex(0), 2.0);
    for (double t : knots) {
      EXPECT_LE(source_test::DistanceToNearest(run.step_times, t), 1e-12)
          << TrajectorySource::to_string(o.interpolation) << " knot " << t;
    }
    EXPECT_EQ(run.stats.breakpoints, knots.size());
    if (o.interpolation == Interpolation::kLinear) {  // the trapezoids, then the held end value
      double area = values(0, 0) * knots[0];
      for (int j = 0; j + 1 < knots.size(); ++j)
        area += 0.5 * (values(0, j) + values(0, j + 1)) * (knots[j + 1] - knots[j]);
      area += values(0, knots.size() - 1) * (2.0 - knots[knots.size() - 1]);
      EXPECT_NEAR(run.integral[0], area, 1e-5);  // the integrator's tolerance
    }
  }
}

TEST(TrajectorySource, EvaluationAllocatesNothing) {
  const Vector knots = Vec({0.0, 1.0, 2.0, 3.0});
  Matrix values(3, 4);
  values.setRandom();
  TrajectorySource s(knots, values, Cubic(EndCondition::kNotAKnot), "s");
  auto ctx = s.CreateDefaultContext();
  Vector y(3);
  for (double t : {-1.0, 0.5, 2.5, 4.0}) {
    ctx->SetTime(t);
    EXPECT_EQ(test::CountAllocations([&] {
                s.CalcOutput(*ctx, s.y(), y);
                s.CalcOutput(*ctx, s.ydot(), y);
                s.CalcOutput(*ctx, s.yddot(), y);
              }),
              0);
  }
}

TEST(TrajectorySource, RejectsBadParameters) {
  const std::string p = "TrajectorySource 't': parameter ";
  const Matrix row = Matrix::Ones(1, 3);
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({1.0}), Matrix::Ones(1, 1), "t"); }),
              HasSubstr(p + "'knots' is [1]; expected at least 2 knots"));
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vector(0), Matrix(1, 0), "t"); }),
              HasSubstr(p + "'knots' is empty; expected at least 2 knots"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(Vec({0, 1, 1}), row, "t"); }),
              HasSubstr(p + "'knots' is [0, 1, 1]; expected strictly increasing times, but knots[2] = 1 <= "
                            "knots[1] = 1"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(Vec({0, 2, 1}), row, "t"); }),
              HasSubstr("expected strictly increasing times, but knots[2] = 1 <= knots[1] = 2"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(Vec({0, NAN, 1}), row, "t"); }), HasSubstr(p + "'knots' is [0, nan, 1]"));
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({0, 1, 2}), Matrix::Ones(3, 2), "t"); }),
              HasSubstr(p + "'values' is of shape 3 x 2; expected n x 3: one column per knot, one row per output "
                            "entry"));
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({0, 1, 2}), Matrix(0, 3), "t"); }),
              HasSubstr(p + "'values' is of shape 0 x 3"));
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({0, 1}), Matrix::Constant(1, 2, INFINITY), "t"); }),
              HasSubstr(p + "'values' is [inf, inf]"));
  const Vector k3 = Vec({0, 1, 2});
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(k3, row, Cubic(EndCondition::kClamped), "t"); }),
              HasSubstr(p + "'start_slope' is missing; expected 1 slopes (one per output entry) for the clamped "
                            "cubic"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(k3, row, Cubic(EndCondition::kClamped, Vec({0}), Vec({0, 1})), "t"); }),
              HasSubstr(p + "'end_slope' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(k3, row, Cubic(EndCondition::kClamped, Vec({NAN}), Vec({0})), "t"); }),
              HasSubstr(p + "'start_slope' is [nan]"));
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(k3, row, Cubic(EndCondition::kNatural, Vec({0}), Vec({0})), "t"); }),
              HasSubstr(p + "'start_slope' is given; expected no end slopes unless interpolation is 'cubic' with "
                            "end_condition 'clamped'"));
  Options pchip_clamped = Pchip();
  pchip_clamped.end_condition = EndCondition::kClamped;
  EXPECT_THAT(ErrorOf([&] { TrajectorySource(k3, row, pchip_clamped, "t"); }),
              HasSubstr(p + "'end_condition' is clamped; expected no end condition for interpolation 'pchip'"));
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({0, 1e-320}), Matrix::Ones(1, 2) * 1e300, "t"); }),
              HasSubstr("no error"));  // a constant: every secant is 0
  EXPECT_THAT(ErrorOf([] { TrajectorySource(Vec({0, 1e-300}), (Matrix(1, 2) << 0, 1e300).finished(), "t"); }),
              HasSubstr(p + "'knots' is [0, 1e-300]; expected knots far enough apart for finite slopes"));
}

TEST(TrajectorySource, RegistryBuildsItWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  Matrix values(2, 3);
  values << 1, 2, 3,  //
      4, 5, 6;
  auto block = registry.Make("trajectory_source", "t",
                             {{"knots", {0, 1, 2}}, {"values", MatrixParameter(values)}, {"start_slope", {0.5}},
                              {"end_slope", {1, -1}}},
                             {{"interpolation", "cubic"}, {"end_condition", "clamped"}});
  auto* s = dynamic_cast<TrajectorySource*>(block.get());
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->values(), values);  // {rows, cols, row-major data}: one row per output entry
  EXPECT_EQ(s->knots(), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(s->interpolation(), Interpolation::kCubic);
  EXPECT_EQ(s->end_condition(), EndCondition::kClamped);
  EXPECT_EQ(At(*s, s->ydot(), 0.0), Vec({0.5, 0.5}));
  EXPECT_NEAR(Yd(*s, Before(2.0), 1), -1.0, 1e-9);
  for (const char* method : {"linear", "pchip"}) {
    auto other = registry.Make("trajectory_source", "t", {{"knots", {0, 1, 2}}, {"values", MatrixParameter(values)}},
                               {{"interpolation", method}});
    EXPECT_STREQ(TrajectorySource::to_string(dynamic_cast<TrajectorySource&>(*other).interpolation()), method);
  }
  auto natural = registry.Make("trajectory_source", "t", {{"knots", {0, 1, 2}}, {"values", {1, 3, 0, 1, 0}}},
                               {{"interpolation", "cubic"}, {"end_condition", "natural"}});
  EXPECT_NEAR(Y(dynamic_cast<TrajectorySource&>(*natural), 0.5), 0.6875, 1e-15);
  EXPECT_THAT(ErrorOf([&] {
                registry.Make("trajectory_source", "t", {{"knots", {0, 1}}, {"values", {1, 2, 0, 1}}},
                              {{"interpolation", "spline"}});
              }),
              HasSubstr("MakeBlock('trajectory_source', 't'): parameter 'interpolation' is 'spline'; expected one of "
                        "'linear', 'cubic', 'pchip'"));
  EXPECT_THAT(ErrorOf([&] {
                registry.Make("trajectory_source", "t", {{"knots", {0, 1}}, {"values", {1, 2, 0, 1}}},
                              {{"interpolation", "cubic"}, {"end_condition", "periodic"}});
              }),
              HasSubstr("parameter 'end_condition' is 'periodic'; expected one of 'not_a_knot', 'clamped', 'natural'"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("trajectory_source", "t", {{"knots", {0, 1}}, {"values", {2, 1, 0, 1}}}); }),
              HasSubstr("parameter 'values' is of shape 2 x 1; expected n x 2"));
  EXPECT_THAT(ErrorOf([&] {
                registry.Make("trajectory_source", "t", {{"knots", {0, 1}}, {"values", {1, 2, 0, 1}}},
                              {{"end_condition", "natural"}});
              }),
              HasSubstr("parameter 'end_condition' is natural; expected no end condition for interpolation 'linear'"));
  const std::string describe = registry.Describe("trajectory_source");
  EXPECT_THAT(describe, HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(describe, HasSubstr("output ydot (size 1) reads no input"));
  EXPECT_THAT(describe, HasSubstr("output yddot (size 1) reads no input"));
}

}  // namespace
}  // namespace blockwork
