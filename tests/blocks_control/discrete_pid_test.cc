#include <blockwork/blocks/control/discrete_pid.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;
using Method = DiscreteIntegrationMethod;
using AntiWindup = DiscretePidAntiWindup;

Vector One(double x) { return Vector::Constant(1, x); }

constexpr double kT = 0.05, kOffset = 0.02, kKp = 1.2, kKi = 3.0, kKd = 0.05, kN = 8.0, kKb = 2.0;
constexpr double kLower = -1.0, kUpper = 1.2, kI0 = 0.1;

double E(double t) { return 1.5 * std::sin(2.0 * t) + 0.3; }
double Sat(double u) { return std::min(std::max(u, kLower), kUpper); }

struct Case {
  Method method;
  bool filtered;
  AntiWindup anti_windup;
};

// The recursions of the header, iterated by hand in another form: the
// derivative filter as its difference equation in D alone (from D(z)), the
// back-calculation by solving for I_k region by region.
struct Hand {
  std::vector<double> y, integral;
};
Hand Iterate(const Case& c, int count) {
  Hand h;
  double i_prev = kI0, v_prev = 0.0, d_prev = 0.0, e_prev = 0.0;
  for (int k = 0; k < count; ++k) {
    const double e = E(kOffset + k * kT);
    const double p = kKp * e;
    double d = 0.0, integral = kI0;
    if (k > 0) {
      const double de = e - e_prev, a = kN * kT;
      if (!c.filtered) d = kKd * de / kT;
      else if (c.method == Method::kForwardEuler) d = (1.0 - a) * d_prev + kKd * kN * de;
      else if (c.method == Method::kBackwardEuler) d = (d_prev + kKd * kN * de) / (1.0 + a);
      else d = ((1.0 - a / 2) * d_prev + kKd * kN * de) / (1.0 + a / 2);
    }
    double v = kKi * e;
    if (k > 0) {
      // I_k = i_prev + w_prev v_prev + w v (FE: 1, 0; BE: 0, 1; TR: 1/2, 1/2, times T).
      const double w_prev = c.method == Method::kForwardEuler ? kT : c.method == Method::kTrapezoidal ? kT / 2 : 0.0;
      const double w = c.method == Method::kBackwardEuler ? kT : c.method == Method::kTrapezoidal ? kT / 2 : 0.0;
      const double known = i_prev + w_prev * v_prev;
      integral = known + w * kKi * e;
      if (c.anti_windup == AntiWindup::kBackCalculation && w > 0.0) {
        // I = known + w (ki e + kb (sat(u) - u)), u = p + d + I: try each region.
        for (double limit : {kUpper, kLower}) {
          const double candidate = (known + w * kKi * e + w * kKb * (limit - p - d)) / (1.0 + w * kKb);
          const double u = p + d + candidate;
          if ((limit == kUpper && u > kUpper) || (limit == kLower && u < kLower)) integral = candidate;
        }
      }
      if (c.anti_windup == AntiWindup::kClamping) {
        const double u_tentative = p + d + integral;
        if (kKi * e * (u_tentative - Sat(u_tentative)) > 0.0) integral = known, v = 0.0;
      }
    } else if (c.anti_windup == AntiWindup::kClamping) {
      const double u_first = p + kI0;
      if (kKi * e * (u_first - Sat(u_first)) > 0.0) v = 0.0;
    }
    const double u = p + d + integral;
    if (c.anti_windup == AntiWindup::kBackCalculation) v = kKi * e + kKb * (Sat(u) - u);
    h.y.push_back(Sat(u));
    h.integral.push_back(integral);
    i_prev = integral, v_prev = v, d_prev = d, e_prev = e;
  }
  return h;
}

std::unique_ptr<DiscretePid> MakePid(const Case& c) {
  DiscretePid::Options o;
  o.method = c.method;
  o.offset = kOffset;
  if (c.filtered) o.filter_coefficient = One(kN);
  o.lower = One(kLower);
  o.upper = One(kUpper);
  o.anti_windup = c.anti_windup;
  if (c.anti_windup == AntiWindup::kBackCalculation) o.kb = One(kKb);
  o.initial_integral = One(kI0);
  return std::make_unique<DiscretePid>(kKp, kKi, kKd, 1, kT, "pid", o);
}

TEST(DiscretePid, EveryVariantFollowsTheHandIteratedRecursion) {
  const int count = 80;  // 4 s: the error's swing saturates both limits
  for (Method m : {Method::kForwardEuler, Method::kBackwardEuler, Method::kTrapezoidal}) {
    for (bool filtered : {false, true}) {
      for (AntiWindup aw : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
        const Case c{m, filtered, aw};
        const Hand hand = Iterate(c, count);
        DiagramBuilder b("loop");
        auto* src = b.AddSystem<TimeFunctionSource>(
            1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = E(t); }), "src");
        auto* pid = b.AddSystem(MakePid(c));
        b.Connect(src->get_output_port(), pid->get_input_port());
        b.ExportOutput(pid->get_output_port(), "y");
        auto diagram = b.Build();
        Simulator sim(*diagram);
        sim.AdvanceTo(0.01);
        EXPECT_EQ(diagram->get_output_port().Eval(sim.get_context())[0], kI0);  // sat(I_0) before t_0
        int saturated = 0;
        for (int k = 0; k < count; ++k) {
          const double t_k = kOffset + k * kT;
          for (double t : {t_k, t_k + 0.5 * kT}) {  // at the tick (after its events) and held
            sim.AdvanceTo(t);
            ASSERT_NEAR(diagram->get_output_port().Eval(sim.get_context())[0], hand.y[k], 1e-12)
                << to_string(m) << (filtered ? " filtered " : " ") << to_string(aw) << ", k = " << k;
          }
          ASSERT_NEAR(pid->integral(sim.get_context())[0], hand.integral[k], 1e-12) << "k = " << k;
          saturated += hand.y[k] == kUpper || hand.y[k] == kLower;
        }
        EXPECT_GT(saturated, 10);  // the limits (and so the anti-windup) are exercised
      }
    }
  }
}

TEST(DiscretePid, TheAntiWindupSchemesDiffer) {
  const Hand none = Iterate({Method::kTrapezoidal, true, AntiWindup::kNone}, 80);
  const Hand clamp = Iterate({Method::kTrapezoidal, true, AntiWindup::kClamping}, 80);
  const Hand back = Iterate({Method::kTrapezoidal, true, AntiWindup::kBackCalculation}, 80);
  EXPECT_GT(*std::max_element(none.integral.begin(), none.integral.end()),
            *std::max_element(clamp.integral.begin(), clamp.integral.end()) + 0.5);
  EXPECT_GT(*std::max_element(none.integral.begin(), none.integral.end()),
            *std::max_element(back.integral.begin(), back.integral.end()) + 0.5);
  EXPECT_NE(clamp.y, back.y);
}

TEST(DiscretePid, PiOnAConstantErrorIsAnExactRamp) {
  // forward Euler, e = 0.5: I_k = ki T e k, y_k = kp e + I_k (held between ticks).
  DiscretePid pid(2.0, 4.0, 0.0, 1, 0.25, "pid");
  EXPECT_TRUE(pid.get_output_port().feedthrough().empty());
  EXPECT_EQ(pid.num_discrete_states(), 7);
  auto ctx = pid.CreateDefaultContext();
  ctx->FixInputPortValue(pid.e(), One(0.5));
  Vector next(7);
  double integral = 0.0;
  for (int k = 0; k < 10; ++k) {
    next = ctx->discrete_state();
    pid.CalcDiscreteUpdate(*ctx, next);
    ctx->get_mutable_discrete_state() = next;
    if (k > 0) integral += 0.25 * (4.0 * 0.5);
    EXPECT_DOUBLE_EQ(pid.get_output_port().Eval(*ctx)[0], 2.0 * 0.5 + integral) << "k = " << k;
  }
}

TEST(DiscretePid, ClampingHoldsTheIntegralInSaturation) {
  DiscretePid::Options o;
  o.upper = One(1.0);
  o.anti_windup = AntiWindup::kClamping;
  o.method = Method::kBackwardEuler;
  DiscretePid pid(0.0, 1.0, 0.0, 1, 0.1, "pid", o);
  auto ctx = pid.CreateDefaultContext();
  ctx->FixInputPortValue(pid.e(), One(2.0));  // I rises by 0.2 per tick until the limit
  Vector next(pid.num_discrete_states());
  Vector y(1);
  long allocations = 0;
  for (int k = 0; k < 12; ++k) {
    next = ctx->discrete_state();
    allocations += test::CountAllocations([&] {
      pid.CalcDiscreteUpdate(*ctx, next);
      pid.CalcOutput(*ctx, pid.y(), y);
    });
    ctx->get_mutable_discrete_state() = next;
  }
  EXPECT_EQ(allocations, 0);
  // I: 0, 0.2, 0.4, ..., 1.0 (k = 5); 1.2 would saturate with e pushing on: held.
  EXPECT_NEAR(pid.integral(*ctx)[0], 1.0, 1e-15);
  EXPECT_EQ(pid.get_output_port().Eval(*ctx)[0], 1.0);
  ctx->FixInputPortValue(pid.e(), One(-1.0));  // pushing back in: integrates at once
  next = ctx->discrete_state();
  pid.CalcDiscreteUpdate(*ctx, next);
  EXPECT_NEAR(next[1], 0.9, 1e-15);
}

TEST(DiscretePid, RejectsBadArguments) {
  auto make = [](DiscretePid::Options o, double period = 0.1) { DiscretePid(1.0, 1.0, 1.0, 1, period, "pid", o); };
  DiscretePid::Options o;
  EXPECT_THAT(ErrorOf([&] { make(o, 0.0); }),
              HasSubstr("DiscretePid 'pid': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([&] { make(o, -1.0); }), HasSubstr("parameter 'period' is -1"));
  o.offset = -0.1;
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscretePid 'pid': parameter 'offset' is -0.1"));
  o = {};
  o.filter_coefficient = One(0.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscretePid 'pid': parameter 'filter_coefficient' is [0]"));
  o.filter_coefficient = One(25.0);  // N T = 2.5 with forward Euler: unstable
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("DiscretePid 'pid': parameter 'filter_coefficient' is [25]; expected filter_coefficient * "
                        "period < 2 with method forward_euler"));
  o.method = Method::kTrapezoidal;  // stable for any N > 0
  EXPECT_EQ(ErrorOf([&] { make(o); }), "(no error)");
  o = {};
  o.anti_windup = AntiWindup::kBackCalculation;
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("DiscretePid 'pid': parameter 'kb' is not given; expected back-calculation gains"));
  o.kb = One(-1.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscretePid 'pid': parameter 'kb' is [-1]"));
  o.anti_windup = AntiWindup::kClamping;
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("expected no kb unless anti_windup is back_calculation"));
  o = {};
  o.lower = One(1.0);
  o.upper = One(0.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("DiscretePid 'pid': parameter 'lower' is [1]; expected lower <= upper entrywise"));
  o = {};
  o.initial_integral = Vector::Ones(2);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscretePid 'pid': parameter 'initial_integral'"));
  EXPECT_THAT(ErrorOf([] { DiscretePid(One(1.0), Vector::Ones(2), One(1.0), 0.1, "pid"); }),
              HasSubstr("DiscretePid 'pid': parameter 'ki'"));
  EXPECT_THAT(ErrorOf([] { DiscretePid(1.0, 1.0, 1.0, 0, 0.1, "pid"); }),
              HasSubstr("DiscretePid 'pid': parameter 'size' is 0"));
  EXPECT_THAT(ErrorOf([] { ParseDiscretePidAntiWindup("DiscretePid", "pid", "conditional"); }),
              HasSubstr("DiscretePid 'pid': parameter 'anti_windup' is 'conditional'; expected one of none, clamping, "
                        "back_calculation"));
}

TEST(DiscretePid, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterControlBlocks(registry);
  auto made = registry.Make("discrete_pid", "pid",
                            {{"period", {0.01}}, {"kp", {1.0}}, {"ki", {2.0}}, {"kd", {0.1}}, {"size", {2}},
                             {"offset", {0.005}}, {"filter_coefficient", {50.0}}, {"lower", {-1.0}},
                             {"upper", {1.0}}, {"kb", {0.5, 0.7}}, {"initial_integral", {0.2}}},
                            {{"method", "trapezoidal"}, {"anti_windup", "back_calculation"}});
  const auto& pid = dynamic_cast<const DiscretePid&>(*made);
  EXPECT_EQ(pid.size(), 2);
  EXPECT_EQ(pid.period(), 0.01);
  EXPECT_EQ(pid.offset(), 0.005);
  EXPECT_EQ(pid.method(), Method::kTrapezoidal);
  EXPECT_EQ(pid.anti_windup(), AntiWindup::kBackCalculation);
  EXPECT_EQ(pid.kp(), Vector::Constant(2, 1.0));
  EXPECT_EQ(pid.ki(), Vector::Constant(2, 2.0));
  EXPECT_EQ(pid.kd(), Vector::Constant(2, 0.1));
  EXPECT_EQ(pid.filter_coefficient(), Vector::Constant(2, 50.0));
  EXPECT_EQ(pid.kb()[1], 0.7);
  EXPECT_EQ(pid.lower(), Vector::Constant(2, -1.0));
  EXPECT_EQ(pid.upper(), Vector::Constant(2, 1.0));
  EXPECT_EQ(pid.get_input_port("e").size(), 2);
  EXPECT_EQ(pid.get_output_port("y").size(), 2);
  auto ctx = pid.CreateDefaultContext();
  EXPECT_EQ(pid.integral(*ctx), Vector::Constant(2, 0.2));
  const std::unique_ptr<System> made_plain = registry.Make("discrete_pid", "p", {{"period", {0.1}}});
  const auto& plain = dynamic_cast<const DiscretePid&>(*made_plain);
  EXPECT_EQ(plain.method(), Method::kForwardEuler);
  EXPECT_EQ(plain.anti_windup(), AntiWindup::kNone);
  EXPECT_EQ(plain.filter_coefficient().size(), 0);
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_pid", "p", {{"period", {0.1}}}, {{"method", "euler"}}); }),
              HasSubstr("DiscretePid 'p': parameter 'method' is 'euler'; expected one of forward_euler, "
                        "backward_euler, trapezoidal"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_pid", "p", {{"period", {0.1}}}, {{"anti_windup", "x"}}); }),
              HasSubstr("parameter 'anti_windup' is 'x'; expected one of none, clamping, back_calculation"));
  EXPECT_THAT(registry.Describe("discrete_pid"), HasSubstr("output y (size 1) reads no input"));
}

}  // namespace
}  // namespace blockwork
