#include <blockwork/framework/analysis/linearize.h>

#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/range_stop.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

// theta'' = -(g/l) sin(theta) - b theta' + u / (m l^2), y = theta.
class Pendulum final : public LeafSystem {
 public:
  Pendulum() : LeafSystem("pendulum") {
    DeclareContinuousState(Vector::Zero(2), {"theta", "omega"});
    u_ = DeclareInputPort("torque", 1);
    DeclareVectorOutputPort("theta", 1, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y[0] = c.continuous_state()[0]; });
  }
  static constexpr double g = 9.81, l = 0.7, b = 0.3, m = 1.5;

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef dx) const override {
    const ConstVectorMap x = c.continuous_state();
    dx[0] = x[1];
    dx[1] = -(g / l) * std::sin(x[0]) - b * x[1] + c.input(u_)[0] / (m * l * l);
  }
  InputPortIndex u_;
};

TEST(Linearize, PendulumMatchesItsAnalyticJacobian) {
  Pendulum pendulum;
  auto context = pendulum.CreateDefaultContext();
  const double theta0 = 0.6, omega0 = -0.4;
  context->get_mutable_continuous_state() << theta0, omega0;
  context->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 0.8));
  const Linearization lin = Linearize(pendulum, *context);
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -(Pendulum::g / Pendulum::l) * std::cos(theta0), -Pendulum::b;
  B << 0, 1 / (Pendulum::m * Pendulum::l * Pendulum::l);
  C << 1, 0;
  EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(lin.C, C);  // a linear output is differentiated exactly
  EXPECT_EQ(lin.D, Matrix::Zero(1, 1));
  EXPECT_FALSE(lin.is_discrete());
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"pendulum.theta", "pendulum.omega"}));
  EXPECT_TRUE(lin.warnings.empty());
  // The hanging equilibrium: a damped pair, -b/2 +- j sqrt(g/l - b^2/4).
  context->get_mutable_continuous_state().setZero();
  context->FixInputPortValue(InputPortIndex(0), Vector::Zero(1));
  const Eigen::VectorXcd poles = Eigenvalues(Linearize(pendulum, *context).A);
  const double wd = std::sqrt(Pendulum::g / Pendulum::l - Pendulum::b * Pendulum::b / 4);
  ASSERT_EQ(poles.size(), 2);
  EXPECT_NEAR(poles[0].real(), -Pendulum::b / 2, 1e-8);
  EXPECT_NEAR(poles[0].imag(), wd, 1e-8);  // the positive imaginary part first
  EXPECT_NEAR(poles[1].imag(), -wd, 1e-8);
  // With eigenvectors: the same order, and A v = lambda v.
  const Matrix A0 = Linearize(pendulum, *context).A;
  const EigenPairs pairs = EigenDecomposition(A0);
  ASSERT_EQ(pairs.values.size(), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(pairs.values[k], poles[k]);
    const Eigen::VectorXcd v = pairs.vectors.col(k);
    EXPECT_LT((A0.cast<std::complex<double>>() * v - pairs.values[k] * v).norm(), 1e-9 * v.norm());
  }
  EXPECT_EQ(ContinuousStateNames(pendulum), lin.state_names);
  // The caller's context is not changed.
  EXPECT_EQ(context->continuous_state(), Vector::Zero(2));
}

// u -> [stage: lag (tau) -> gain k] -> integrator; outputs: the integrator
// and (feedthrough) the gain's output.
std::unique_ptr<Diagram> NestedChain(double tau, double k) {
  DiagramBuilder inner("stage");
  auto* lag = inner.AddSystem<FirstOrderLag>(tau, 1, "lag");
  auto* gain = inner.AddSystem<Gain>(k, 1, "k");
  inner.Connect(lag->get_output_port(), gain->get_input_port());
  inner.ExportInput(lag->get_input_port(), "u");
  inner.ExportOutput(gain->get_output_port(), "y");
  DiagramBuilder outer("loop");
  auto* stage = outer.AddSystem(inner.Build());
  auto* integrator = outer.AddSystem<Integrator>(1, "integral");
  outer.Connect(stage->get_output_port(), integrator->get_input_port());
  outer.ExportInput(stage->get_input_port(), "u");
  outer.ExportOutput(integrator->get_output_port(), "x");
  outer.ExportOutput(stage->get_output_port(), "ky");
  return outer.Build();
}

TEST(Linearize, NestedDiagramStacksItsLeavesInStorageOrder) {
  const double tau = 0.5, k = 3.0;
  auto diagram = NestedChain(tau, k);
  auto context = diagram->CreateDefaultContext();
  context->get_mutable_continuous_state() << 0.2, -1.0;
  context->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 2.0));
  const Linearization lin = Linearize(*diagram, *context);
  Matrix A(2, 2), B(2, 1), C(2, 2), D(2, 1);
  A << -1 / tau, 0, k, 0;
  B << 1 / tau, 0;
  C << 0, 1, k, 0;
  D << 0, 0;
  EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((lin.C - C).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(lin.D, D);
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"loop/stage/lag.x0", "loop/integral.x0"}));
  // A subset of ports, in the order asked: only the feedthrough output.
  const Linearization part = Linearize(*diagram, *context, {InputPortIndex(0)}, {OutputPortIndex(1)});
  EXPECT_EQ(part.C.rows(), 1);
  EXPECT_LT((part.C - C.row(1)).cwiseAbs().maxCoeff(), 1e-10);
  // No inputs listed: B and D have no columns.
  const Linearization none = Linearize(*diagram, *context, {}, {OutputPortIndex(0)});
  EXPECT_EQ(none.B.cols(), 0);
  EXPECT_EQ(none.D.cols(), 0);
}

TEST(Linearize, PurelyDiscreteSystemGivesTheUpdateMap) {
  // u -> zoh1 -> gain 2 -> zoh2: x1[k+1] = u, x2[k+1] = 2 x1[k], y = x2.
  DiagramBuilder b("sampled");
  auto* z1 = b.AddSystem<ZeroOrderHold>(1, 0.1, 0.0, "z1");
  auto* g = b.AddSystem<Gain>(2.0, 1, "g");
  auto* z2 = b.AddSystem<ZeroOrderHold>(1, 0.1, 0.0, "z2");
  b.Connect(z1->get_output_port(), g->get_input_port());
  b.Connect(g->get_output_port(), z2->get_input_port());
  b.ExportInput(z1->get_input_port(), "u");
  b.ExportOutput(z2->get_output_port(), "y");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  context->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 1.0));
  const Linearization lin = Linearize(*diagram, *context);
  EXPECT_TRUE(lin.is_discrete());
  EXPECT_EQ(lin.period, 0.1);
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 0, 2, 0;
  B << 1, 0;
  C << 0, 1;
  EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(lin.C, C);
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"sampled/z1.xd0", "sampled/z2.xd0"}));

  // Two rates: no single-rate linearization.
  DiagramBuilder two("two_rates");
  auto* fast = two.AddSystem<ZeroOrderHold>(1, 0.1, 0.0, "fast");
  auto* slow = two.AddSystem<ZeroOrderHold>(1, 0.3, 0.0, "slow");
  two.Connect(fast->get_output_port(), slow->get_input_port());
  two.ExportInput(fast->get_input_port(), "u");
  auto d2 = two.Build();
  auto c2 = d2->CreateDefaultContext();
  c2->FixInputPortValue(InputPortIndex(0), Vector::Zero(1));
  EXPECT_THAT(ErrorOf([&] { Linearize(*d2, *c2); }),
              HasSubstr("Linearize: system 'two_rates' is purely discrete but its discrete updates have different "
                        "periods: 0.10000000000000001 (system 'two_rates/fast'), 0.29999999999999999 (system "
                        "'two_rates/slow')"));
}

TEST(Linearize, HybridSystemHoldsItsDiscreteState) {
  // u -> zoh -> integrator: A covers the integrator only, and the held sample
  // does not depend on u (B = 0).
  DiagramBuilder b("hybrid");
  auto* zoh = b.AddSystem<ZeroOrderHold>(1, 0.1, 0.0, "zoh");
  auto* integral = b.AddSystem<Integrator>(1, "integral");
  b.Connect(zoh->get_output_port(), integral->get_input_port());
  b.ExportInput(zoh->get_input_port(), "u");
  b.ExportOutput(integral->get_output_port(), "x");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  context->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 5.0));
  const Linearization lin = Linearize(*diagram, *context);
  EXPECT_FALSE(lin.is_discrete());
  EXPECT_EQ(lin.A, Matrix::Zero(1, 1));
  EXPECT_EQ(lin.B, Matrix::Zero(1, 1));
  EXPECT_EQ(lin.C, Matrix::Identity(1, 1));
}

TEST(Linearize, WarnsOfAWitnessAtTheOperatingPoint) {
  // integrator -> range_stop [-1, 1]: at x = 1 the upper witness is zero.
  DiagramBuilder b("guarded");
  auto* integral = b.AddSystem<Integrator>(1, "integral");
  b.AddSystem<RangeStop>(-1.0, 1.0, 1, "stop");
  b.Connect("integral.y", "stop.u");
  b.ExportInput(integral->get_input_port(), "u");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  context->FixInputPortValue(InputPortIndex(0), Vector::Zero(1));
  context->get_mutable_continuous_state() << 0.5;
  EXPECT_TRUE(Linearize(*diagram, *context).warnings.empty());
  // Within the step (6e-6) of the limit, and on it.
  for (double x : {1.0 - 1e-6, 1.0}) {
    context->get_mutable_continuous_state() << x;
    const Linearization lin = Linearize(*diagram, *context);
    ASSERT_EQ(lin.warnings.size(), 1u) << x;
    EXPECT_EQ(lin.warnings[0].block_path, "guarded/stop");
    EXPECT_EQ(lin.warnings[0].port, "u");
    EXPECT_THAT(lin.warnings[0].reason, HasSubstr("witness function 'u0_above' is "));
    EXPECT_THAT(lin.warnings[0].reason, HasSubstr("changes sign (or is zero) within the difference step"));
  }
  // Outside the step: no warning.
  context->get_mutable_continuous_state() << 1.0 - 1e-4;
  EXPECT_TRUE(Linearize(*diagram, *context).warnings.empty());
}

// dx/dt = -k sat(x / phi): inside the layer |x| < phi the slope is -k / phi.
class BoundaryLayer final : public LeafSystem {
 public:
  BoundaryLayer(double k, double phi) : LeafSystem("layer"), k_(k), phi_(phi) { DeclareContinuousState(1); }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef dx) const override {
    dx[0] = -k_ * std::clamp(c.continuous_state()[0] / phi_, -1.0, 1.0);
  }
  double k_, phi_;
};

TEST(Linearize, CutsTheStepInsideABoundaryLayerNarrowerThanIt) {
  const double k = 5.0, phi = 1e-8;  // the default step is 6e-6
  BoundaryLayer layer(k, phi);
  auto context = layer.CreateDefaultContext();
  const Linearization lin = Linearize(layer, *context);
  EXPECT_NEAR(lin.A(0, 0), -k / phi, 1e-6 * k / phi);
  ASSERT_EQ(lin.warnings.size(), 1u);
  EXPECT_EQ(lin.warnings[0].block_path, "layer");
  EXPECT_EQ(lin.warnings[0].port, "");
  EXPECT_THAT(lin.warnings[0].reason,
              HasSubstr("the slopes by layer.x0 change when the difference step is cut to an eighth"));
  EXPECT_THAT(lin.warnings[0].reason, HasSubstr("after 4 cut(s) the steps "));
  // Without the check: the secant across both corners, -k / h.
  LinearizeOptions once;
  once.max_step_reductions = -1;
  const Linearization secant = Linearize(layer, *context, once);
  EXPECT_NEAR(secant.A(0, 0), -k / once.relative_step, 1e-6 * k / once.relative_step);
  EXPECT_TRUE(secant.warnings.empty());
  // Too few cuts allowed: the column is reported as not differentiable.
  LinearizeOptions two;
  two.max_step_reductions = 2;
  const Linearization stuck = Linearize(layer, *context, two);
  ASSERT_EQ(stuck.warnings.size(), 1u);
  EXPECT_THAT(stuck.warnings[0].reason, HasSubstr("agrees with the next: the system is not differentiable there"));
  // A smooth system is not flagged (the pendulum above has no warning).
}

TEST(Linearize, ErrorsNameThePortAndTheProblem) {
  Pendulum pendulum;
  auto context = pendulum.CreateDefaultContext();
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context); }),
              HasSubstr("Linearize: input port 'torque' of system 'pendulum' has no value in the context; fix it at "
                        "the operating point (FixInputPortValue)"));
  context->FixInputPortValue(InputPortIndex(0), Vector::Zero(1));
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, {InputPortIndex(0), InputPortIndex(0)}, {}); }),
              HasSubstr("Linearize: input port 'torque' is listed twice"));
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, {InputPortIndex(3)}, {}); }),
              HasSubstr("Linearize: system 'pendulum' has no input port 3 (it has 1)"));
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, {}, {OutputPortIndex(1)}); }),
              HasSubstr("Linearize: system 'pendulum' has no output port 1 (it has 1)"));
  LinearizeOptions bad;
  bad.relative_step = 0.0;
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, bad); }),
              HasSubstr("Linearize: relative_step is 0; expected a finite number > 0"));
  LinearizeOptions cuts;
  cuts.max_step_reductions = 21;
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, cuts); }),
              HasSubstr("Linearize: max_step_reductions is 21; expected -1 (no check) to 20"));
  LinearizeOptions tolerance;
  tolerance.step_check_tolerance = -1.0;
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context, tolerance); }),
              HasSubstr("Linearize: step_check_tolerance is -1; expected a finite number > 0"));
  Pendulum other;
  EXPECT_THAT(ErrorOf([&] { Linearize(other, *context); }),
              HasSubstr("Linearize: the context is not a root context of system 'pendulum'"));
  context->get_mutable_continuous_state() << 0.0, std::nan("");
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context); }),
              HasSubstr("Linearize: system 'pendulum': the operating point's pendulum.omega is nan; expected a finite "
                        "value"));
  // A finite point whose differences overflow: the torque term is inf there.
  context->get_mutable_continuous_state() << 0.0, 0.0;
  context->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 1.7e308));
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context); }),
              HasSubstr("Linearize: system 'pendulum': the Jacobian [A B; C D] entry (1, 0) is "));
  EXPECT_THAT(ErrorOf([&] { Linearize(pendulum, *context); }),
              HasSubstr(" (pendulum.omega by pendulum.theta); the system is not differentiable there"));
}

TEST(FrequencyResponse, MatchesTheSecondOrderTransferFunction) {
  // G(s) = w0^2 / (s^2 + 2 zeta w0 s + w0^2) in controllable form.
  const double w0 = 3.0, zeta = 0.2;
  Matrix A(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << 0, 1, -w0 * w0, -2 * zeta * w0;
  B << 0, 1;
  C << w0 * w0, 0;
  Vector omega = Vector::LinSpaced(200, 0.0, 30.0);
  const FrequencyResponseData bode = FrequencyResponse(A, B, C, D, omega);
  const Vector magnitude = bode.Magnitude(0, 0), phase = bode.Phase(0, 0);
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const std::complex<double> s(0.0, omega[k]);
    const std::complex<double> G = w0 * w0 / (s * s + 2 * zeta * w0 * s + w0 * w0);
    EXPECT_NEAR(magnitude[k], std::abs(G), 1e-12 * std::max(1.0, std::abs(G)));
    // The phase falls continuously from 0 to near -pi (no wrap to +pi).
    const double expected = -std::atan2(2 * zeta * w0 * omega[k], w0 * w0 - omega[k] * omega[k]);
    EXPECT_NEAR(phase[k], expected, 1e-10) << omega[k];
  }
  EXPECT_NEAR(magnitude[0], 1.0, 1e-14);
  EXPECT_LT(phase[omega.size() - 1], -0.9 * kPi);
}

TEST(FrequencyResponse, DiscreteSystemIsEvaluatedOnTheUnitCircle) {
  // x[k+1] = a x + u, y = x: G(z) = 1 / (z - a), z = exp(j w T).
  const double a = 0.5, T = 0.01;
  const Matrix A = Matrix::Constant(1, 1, a), B = Matrix::Identity(1, 1), C = Matrix::Identity(1, 1);
  const Matrix D = Matrix::Zero(1, 1);
  Vector omega(3);
  omega << 0.0, 100.0, kPi / T;
  const FrequencyResponseData bode = FrequencyResponse(A, B, C, D, omega, T);
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const std::complex<double> z = std::exp(std::complex<double>(0.0, omega[k] * T));
    EXPECT_NEAR(std::abs(bode.response[static_cast<std::size_t>(k)](0, 0) - 1.0 / (z - a)), 0.0, 1e-14);
  }
  EXPECT_NEAR(bode.Magnitude(0, 0)[0], 2.0, 1e-14);         // 1 / (1 - a)
  EXPECT_NEAR(bode.Magnitude(0, 0)[2], 1.0 / 1.5, 1e-14);   // 1 / (-1 - a) at Nyquist
}

TEST(FrequencyResponse, ErrorsNameTheProblem) {
  const Matrix I = Matrix::Identity(1, 1), Z = Matrix::Zero(1, 1);
  EXPECT_THAT(ErrorOf([&] { FrequencyResponse(Matrix::Zero(2, 1), I, I, Z, Vector::Zero(1)); }),
              HasSubstr("FrequencyResponse: inconsistent shapes A 2x1, B 1x1, C 1x1, D 1x1"));
  EXPECT_THAT(ErrorOf([&] { FrequencyResponse(Z, I, I, Z, Vector::Constant(1, -1.0)); }),
              HasSubstr("FrequencyResponse: omega[0] is -1; expected finite and >= 0"));
  // An integrator has its pole at s = 0.
  EXPECT_THAT(ErrorOf([&] { FrequencyResponse(Z, I, I, Z, Vector::Zero(1)); }),
              HasSubstr("sI - A is singular at omega = 0 rad/s (a pole on the imaginary axis)"));
  EXPECT_THAT(ErrorOf([&] { Eigenvalues(Matrix::Zero(2, 3)); }), HasSubstr("the matrix is 2x3; expected a square"));
}

}  // namespace
}  // namespace blockwork
