// Tests of DerivativeFilter (docs/model.md §6): critically damped second-order
// state-variable filter, Y/U = ω_f²/(s+ω_f)².
#include <blockwork/blocks/robot/derivative_filter.h>

#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"
#include "support/evaluation_allocations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

namespace blockwork::robot {
namespace {

TEST(DerivativeFilter, ValidatesParameters) {
  DerivativeFilterParams p;
  p.omega_f = 0.0;
  EXPECT_EQ(test::ErrorOf([&] { DerivativeFilter f(p, "df"); }),
            "DerivativeFilter 'df': parameter 'omega_f' is 0; expected a finite value > 0");
  p = {};
  p.size = 0;
  EXPECT_EQ(test::ErrorOf([&] { DerivativeFilter f(p, "df"); }),
            "DerivativeFilter 'df': parameter 'size' is 0; expected a size > 0");
}

TEST(DerivativeFilter, FeedthroughAndFixedInputDerivatives) {
  DerivativeFilterParams p;
  p.size = 3;
  p.omega_f = 50.0;
  DerivativeFilter f(p);
  EXPECT_TRUE(f.get_output_port("y").feedthrough().empty());
  EXPECT_TRUE(f.get_output_port("yd").feedthrough().empty());
  EXPECT_TRUE(f.get_output_port("ydd").HasDirectFeedthrough(f.u_port()));
  EXPECT_EQ(f.num_continuous_states(), 6);

  auto c = f.CreateDefaultContext();
  const Vector u = (Vector(3) << 1.0, -2.0, 0.5).finished();
  c->FixInputPortValue(f.u_port(), u);
  // Starts at rest on its input.
  f.RunInitializationEvents(*c);
  EXPECT_EQ((c->continuous_state().head(3) - u).norm(), 0.0);
  EXPECT_EQ(c->continuous_state().tail(3).norm(), 0.0);
  EXPECT_EQ(test::Derivatives(f, *c).norm(), 0.0);

  // An arbitrary state: ż1 = z2, ż2 = ω²(u − z1) − 2ω z2, ydd = ż2.
  const Vector z = (Vector(6) << 0.1, 0.2, 0.3, 4.0, -5.0, 6.0).finished();
  c->get_mutable_continuous_state() = z;
  const Vector d = test::Derivatives(f, *c);
  const Vector ydd = f.get_output_port("ydd").Eval(*c);
  for (int i = 0; i < 3; ++i) {
    const double z2dot = 2500.0 * (u(i) - z(i)) - 100.0 * z(3 + i);
    EXPECT_DOUBLE_EQ(d(i), z(3 + i));
    EXPECT_DOUBLE_EQ(d(3 + i), z2dot);
    EXPECT_DOUBLE_EQ(ydd(i), z2dot);
    EXPECT_DOUBLE_EQ(f.get_output_port("y").Eval(*c)(i), z(i));
    EXPECT_DOUBLE_EQ(f.get_output_port("yd").Eval(*c)(i), z(3 + i));
  }
}

// On u = sin(ωt), ω ≪ ω_f, after the transient the errors of y, yd, ydd
// against u, u̇, ü are sinusoids of amplitude ωᵏ |F(jω) − 1| (k = 0, 1, 2),
// F(s) = ω_f²/(s+ω_f)², since Yd = s Y and Ydd = s² Y. With ω/ω_f = ε:
// |F − 1| ≈ 2ε (the phase lag 2ε dominates). Measured max errors must lie
// within [0.95, 1.05] of that analytic amplitude.
TEST(DerivativeFilter, SineErrorsMatchAnalyticLag) {
  const double omega_f = 1000.0, omega = 10.0;
  DerivativeFilterParams p;
  p.size = 2;
  p.omega_f = omega_f;
  DiagramBuilder b("df_sine");
  // Component 1 is a scaled, phase-shifted copy: the filter is per component.
  auto* src = b.AddSystem<TimeFunctionSource>(
      2, TimeFunctionSource::WritingFunction([omega](double t, VectorRef y) {
        y(0) = std::sin(omega * t);
        y(1) = 3.0 * std::sin(omega * t + 1.0);
      }),
      "u");
  auto* f = b.AddSystem<DerivativeFilter>(p, "filter");
  b.Connect(src->get_output_port(), f->get_input_port("u"));
  auto d = b.Build();

  const std::complex<double> jw(0.0, omega);
  const double lag = std::abs(omega_f * omega_f / ((jw + omega_f) * (jw + omega_f)) - 1.0);
  const double bound[3] = {lag, omega * lag, omega * omega * lag};
  EXPECT_NEAR(lag, 2.0 * omega / omega_f, 1e-3 * lag);  // ≈ 2ε = 0.02

  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-11;
  config.max_step = 2e-3;  // the error envelope is sampled densely enough to see its peak
  Simulator sim(*d, config);
  double max_err[2][3] = {{0, 0, 0}, {0, 0, 0}};
  const double t_settle = 0.05;  // transient ~ (1 + ω_f t) e^(−ω_f t) < 1e-19 there
  sim.set_monitor([&](const Context& root) {
    const double t = root.time();
    if (t < t_settle) return MonitorStatus::Continue();
    const Context& fc = root.GetSubsystemContext(*f);
    const Vector y = f->get_output_port("y").Eval(fc);
    const Vector yd = f->get_output_port("yd").Eval(fc);
    const Vector ydd = f->get_output_port("ydd").Eval(fc);
    for (int i = 0; i < 2; ++i) {
      const double a = i == 0 ? 1.0 : 3.0, ph = i == 0 ? 0.0 : 1.0;
      const double wt = omega * t + ph;
      max_err[i][0] = std::max(max_err[i][0], std::abs(y(i) - a * std::sin(wt)) / a);
      max_err[i][1] = std::max(max_err[i][1], std::abs(yd(i) - a * omega * std::cos(wt)) / a);
      max_err[i][2] = std::max(max_err[i][2], std::abs(ydd(i) + a * omega * omega * std::sin(wt)) / a);
    }
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(1.0);  // > 1.5 periods after settling
  ASSERT_FALSE(r.stopped_early) << r.stop_reason;
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(max_err[i][k], 1.05 * bound[k]) << "component " << i << " derivative " << k;
      // The filter really lags by that much (the test would catch a filter
      // that ignored its input dynamics or a different ω_f).
      EXPECT_GE(max_err[i][k], 0.95 * bound[k]) << "component " << i << " derivative " << k;
    }
  }
}

TEST(DerivativeFilter, StartsAtRestOnItsInputInADiagram) {
  DerivativeFilterParams p;
  p.size = 1;
  DiagramBuilder b("df_init");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y(0) = 2.5 + t; }), "u");
  auto* f = b.AddSystem<DerivativeFilter>(p, "filter");
  b.Connect(src->get_output_port(), f->get_input_port("u"));
  auto d = b.Build();
  Simulator sim(*d);
  sim.Initialize();
  const Context& fc = sim.get_context().GetSubsystemContext(*f);
  EXPECT_DOUBLE_EQ(fc.continuous_state()(0), 2.5);
  EXPECT_DOUBLE_EQ(fc.continuous_state()(1), 0.0);
  // A ramp: the derivative estimate reaches 1 with the double pole's lag.
  sim.AdvanceTo(0.05);
  const Context& fc2 = sim.get_context().GetSubsystemContext(*f);
  EXPECT_NEAR(fc2.continuous_state()(1), 1.0, 1e-6);
  // y lags the ramp by 2/ω_f in steady state.
  EXPECT_NEAR(fc2.continuous_state()(0), 2.5 + 0.05 - 2.0 / 1000.0, 1e-6);
}


using test::CountEvaluationAllocations;

TEST(DerivativeFilter, EvaluationDoesNotAllocate) {
  DerivativeFilter f;
  auto c = f.CreateDefaultContext();
  c->FixInputPortValue(f.u_port(), Vector::Ones(2));
  EXPECT_EQ(CountEvaluationAllocations(f, *c), 0);
}

}  // namespace
}  // namespace blockwork::robot
