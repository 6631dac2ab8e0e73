// Tests of the HybridReference block (docs/model.md §4): values, continuity at the
// pieces' joints, analytic derivatives against finite differences, y_d from
// F_d, breakpoints.
#include <blockwork/blocks/robot/hybrid_reference.h>

#include <blockwork/framework/context.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace blockwork::robot {
namespace {

const HybridReferenceParams kSpec;

double F(double t) { return EvaluateHybridReference(kSpec, t).F; }
double Fd(double t) { return EvaluateHybridReference(kSpec, t).Fd; }
double Fdd(double t) { return EvaluateHybridReference(kSpec, t).Fdd; }

TEST(HybridReferenceTest, KnownValues) {
  const double wf = 2 * M_PI / 10.0;
  HybridReferenceValue v = EvaluateHybridReference(kSpec, 0.0);
  EXPECT_EQ(v.x, Vec2(0.40, -0.40));  // the start point of docs/model.md §9
  EXPECT_EQ(v.F, 0.0);
  EXPECT_NEAR(v.Fd, -2.0 * wf, 1e-15);  // Ḟ_d(0) = a_f ω_f ≠ 0 (docs/model.md §4)
  EXPECT_NEAR(v.xd(0), 0.0, 1e-18);
  EXPECT_NEAR(v.xdd(0), 0.05 * std::pow(2 * M_PI / 1.5, 2), 1e-14);  // ẍ_d(0) ≠ 0
  EXPECT_NEAR(F(1.25), -2.0 * std::sin(M_PI / 4), 1e-15);
  EXPECT_EQ(F(5.0), -2.0);
  EXPECT_NEAR(F(8.75), -2.0 * std::sin(2 * M_PI * 3.75 / 10), 1e-15);
  EXPECT_EQ(F(10.5), 0.0);
  EXPECT_EQ(Fd(12.0), 0.0);
  v = EvaluateHybridReference(kSpec, 0.75);  // half an x period: far end of the stroke
  EXPECT_NEAR(v.x(0), 0.50, 1e-15);
}

TEST(HybridReferenceTest, NormalPositionGoalIsForceThroughTheSensorSpring) {
  for (double t = 0.0; t <= 12.0; t += 0.01) {
    const HybridReferenceValue v = EvaluateHybridReference(kSpec, t);
    EXPECT_NEAR(v.x(1), -0.40 + v.F / 100.0, 1e-15) << t;
    EXPECT_NEAR(v.xd(1), v.Fd / 100.0, 1e-15) << t;
    EXPECT_NEAR(v.xdd(1), v.Fdd / 100.0, 1e-15) << t;
    EXPECT_LE(v.x(1), -0.40 + 1e-15) << "the goal never leaves the surface";
  }
}

TEST(HybridReferenceTest, ForceAndItsRateAreContinuousAtT1AndT2) {
  const double e = 1e-9;
  for (double tb : {kSpec.t1, kSpec.t2}) {
    // |Ḟ_d| ≤ 1.26 N/s, so a continuous F_d moves < 3e-9 over ±e; a jump would be O(1).
    EXPECT_NEAR(F(tb - e), F(tb + e), 1e-8) << tb;
    EXPECT_NEAR(Fd(tb - e), Fd(tb + e), 1e-8) << tb;
    EXPECT_NEAR(F(tb), -2.0, 1e-15) << tb;
    // F̈_d jumps by ∓ a_f ω_f² = ∓0.79 N/s² (docs/model.md §4): why t1, t2 are breakpoints.
    const double jump = Fdd(tb + e) - Fdd(tb - e);
    EXPECT_NEAR(std::abs(jump), 2.0 * std::pow(2 * M_PI / 10, 2), 1e-8) << tb;
  }
  EXPECT_LT(Fdd(kSpec.t1 + e) - Fdd(kSpec.t1 - e), 0.0);
  EXPECT_GT(Fdd(kSpec.t2 + e) - Fdd(kSpec.t2 - e), 0.0);
}

TEST(HybridReferenceTest, ForceIsContinuousAtTfButItsRateJumps) {
  // Recorded in docs/model.md ("Departures and why" 1): the third piece
  // ends at T_f with slope −a_f ω_f, and F_d = 0 afterwards, so F_d is C⁰
  // (not C¹) at T_f. Irrelevant to the nominal 10 s run, which ends at T_f;
  // T_f is a breakpoint.
  const double e = 1e-9, wf = 2 * M_PI / 10;
  EXPECT_NEAR(F(kSpec.T_f - e), F(kSpec.T_f + e), 1e-8);
  EXPECT_NEAR(F(kSpec.T_f - e), -2.0 * wf * e, 1e-15);
  EXPECT_NEAR(Fd(kSpec.T_f - e), 2.0 * wf, 1e-12);
  EXPECT_EQ(Fd(kSpec.T_f + e), 0.0);
}

TEST(HybridReferenceTest, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(0.0, 12.0);
  const double h = 1e-5;
  int checked = 0;
  while (checked < 300) {
    const double t = d(rng);
    bool near_break = false;
    for (double tb : {kSpec.t1, kSpec.t2, kSpec.T_f}) near_break |= std::abs(t - tb) < 2 * h;
    if (near_break) continue;
    const HybridReferenceValue v = EvaluateHybridReference(kSpec, t);
    const HybridReferenceValue p = EvaluateHybridReference(kSpec, t + h);
    const HybridReferenceValue m = EvaluateHybridReference(kSpec, t - h);
    // Central differences: truncation ≈ h² f'''/6 ≤ 1e-10 · 0.05 (2π/1.5)³ ≈ 4e-10.
    EXPECT_LE((v.xd - (p.x - m.x) / (2 * h)).norm(), 1e-8) << t;
    EXPECT_LE((v.xdd - (p.xd - m.xd) / (2 * h)).norm(), 1e-7) << t;
    EXPECT_NEAR(v.Fd, (p.F - m.F) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(v.Fdd, (p.Fd - m.Fd) / (2 * h), 1e-8) << t;
    ++checked;
  }
}

TEST(HybridReferenceTest, BlockOutputsTheClosedFormThroughAContext) {
  HybridReference ref;
  EXPECT_EQ(ref.num_input_ports(), 0);
  EXPECT_EQ(ref.num_continuous_states(), 0);
  const char* names[] = {"x_d", "xd_d", "xdd_d", "F_d", "Fd_d"};
  const int sizes[] = {2, 2, 2, 1, 1};
  ASSERT_EQ(ref.num_output_ports(), 5);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(ref.get_output_port(names[k]).size(), sizes[k]);
    EXPECT_TRUE(ref.get_output_port(names[k]).feedthrough().empty()) << names[k];
  }
  auto ctx = ref.CreateDefaultContext();
  for (double t : {0.0, 0.3, 2.5, 4.0, 7.5, 9.1, 10.0, 11.0}) {
    ctx->SetTime(t);
    const HybridReferenceValue v = EvaluateHybridReference(kSpec, t);
    EXPECT_EQ(ref.get_output_port("x_d").Eval(*ctx), Vector(v.x)) << t;
    EXPECT_EQ(ref.get_output_port("xd_d").Eval(*ctx), Vector(v.xd)) << t;
    EXPECT_EQ(ref.get_output_port("xdd_d").Eval(*ctx), Vector(v.xdd)) << t;
    EXPECT_EQ(ref.get_output_port("F_d").Eval(*ctx)(0), v.F) << t;
    EXPECT_EQ(ref.get_output_port("Fd_d").Eval(*ctx)(0), v.Fd) << t;
  }
}

TEST(HybridReferenceTest, DeclaresTheKinksAsBreakpoints) {
  HybridReference ref;
  const std::vector<double>& b = ref.time_breakpoints();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0], 2.5);
  EXPECT_EQ(b[1], 7.5);
  EXPECT_EQ(b[2], 10.0);
}

TEST(HybridReferenceTest, RepeatedForceProfileIsPeriodicWithBreakpointsInEachPeriod) {
  HybridReferenceParams p;
  p.force_repeats = 3;
  for (double t : {0.3, 2.5, 4.0, 7.5, 9.9}) {
    for (int k = 1; k < 3; ++k) {
      const HybridReferenceValue a = EvaluateHybridReference(kSpec, t);
      const HybridReferenceValue b = EvaluateHybridReference(p, t + k * p.T_f);
      EXPECT_NEAR(b.F, a.F, 1e-12) << "t = " << t << ", repeat " << k;
      EXPECT_NEAR(b.Fd, a.Fd, 1e-12);
      EXPECT_NEAR(b.Fdd, a.Fdd, 1e-12);
    }
  }
  EXPECT_EQ(EvaluateHybridReference(p, 30.5).F, 0.0);  // after the last repeat
  EXPECT_EQ(EvaluateHybridReference(p, 9.0).F, F(9.0));  // first period unchanged
  HybridReference ref(p);
  const std::vector<double> expected{2.5, 7.5, 10.0, 12.5, 17.5, 20.0, 22.5, 27.5, 30.0};
  EXPECT_EQ(ref.time_breakpoints(), expected);
  p.force_repeats = 0;
  try {
    HybridReference bad(p);
    ADD_FAILURE() << "force_repeats = 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("force_repeats"), std::string::npos) << e.what();
  }
}

TEST(HybridReferenceTest, ScaledProfileIsAlsoContinuous) {
  HybridReferenceParams p;
  p.T_f = 20.0;
  p.t1 = 5.0;
  p.t2 = 15.0;
  p.a_f = -3.0;
  HybridReference ref(p);  // valid
  const double e = 1e-9;
  for (double tb : {p.t1, p.t2, p.T_f}) {
    EXPECT_NEAR(EvaluateHybridReference(p, tb - e).F, EvaluateHybridReference(p, tb + e).F, 1e-8);
  }
  EXPECT_NEAR(EvaluateHybridReference(p, 10.0).F, -3.0, 1e-15);
}

TEST(HybridReferenceTest, ValidationNamesTheParameter) {
  auto message = [](const HybridReferenceParams& p) { return test::ErrorOf([&] { HybridReference r(p, "ref"); }); };
  EXPECT_EQ(message(HybridReferenceParams()), "(no error)");
  HybridReferenceParams p;
  p.t1 = -2.5;  // the paper's typo
  std::string m = message(p);
  EXPECT_NE(m.find("HybridReference 'ref'"), std::string::npos) << m;
  EXPECT_NE(m.find("t1"), std::string::npos) << m;
  p = HybridReferenceParams();
  p.t1 = 3.0;  // F_d would jump at t1
  EXPECT_NE(message(p).find("t1"), std::string::npos);
  p = HybridReferenceParams();
  p.t2 = 8.0;  // F_d would jump at T_f
  EXPECT_NE(message(p).find("t2"), std::string::npos);
  p = HybridReferenceParams();
  p.t2 = 11.0;  // beyond T_f
  EXPECT_NE(message(p).find("t2"), std::string::npos);
  p = HybridReferenceParams();
  p.T_x = 0.0;
  EXPECT_NE(message(p).find("T_x"), std::string::npos);
  p = HybridReferenceParams();
  p.K_s = -1.0;
  EXPECT_NE(message(p).find("K_s"), std::string::npos);
  p = HybridReferenceParams();
  p.T_f = 0.0;
  EXPECT_NE(message(p).find("T_f"), std::string::npos);
  // Finite but absurd: outside the physical ranges of docs/model.md §4 (an
  // amplitude of 1e308 would only overflow the outputs).
  p = HybridReferenceParams();
  p.A_x = 1e308;
  EXPECT_EQ(message(p), "HybridReference 'ref': parameter 'A_x' is 1e+308; expected a value in [-100, 100] m "
                        "(docs/model.md §4)");
  p = HybridReferenceParams();
  p.a_f = -1e7;
  EXPECT_NE(message(p).find("parameter 'a_f' is -1e+07; expected a value in [-1e+06, 1e+06] N"), std::string::npos)
      << message(p);
  p = HybridReferenceParams();
  p.T_x = 1e-12;
  EXPECT_NE(message(p).find("parameter 'T_x'"), std::string::npos);
}

TEST(HybridReferenceTest, EvaluationDoesNotAllocate) {
  HybridReference ref;
  auto ctx = ref.CreateDefaultContext();
  ctx->SetTime(3.3);
  Vector y2(2), y1(1);
  const long n = test::CountAllocations([&] {
    for (int k = 0; k < 3; ++k) ref.CalcOutput(*ctx, OutputPortIndex(k), y2);
    for (int k = 3; k < 5; ++k) ref.CalcOutput(*ctx, OutputPortIndex(k), y1);
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y1(0), 0.0);  // Ḟ_d on the plateau
}

}  // namespace
}  // namespace blockwork::robot
