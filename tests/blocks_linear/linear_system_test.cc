#include <blockwork/blocks/linear/linear_system.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "blocks/block_test_util.h"
#include "support/allocation_counter.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

Matrix M(int rows, int cols, std::initializer_list<double> row_major) {
  Matrix m(rows, cols);
  auto it = row_major.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  return m;
}

SimulatorConfig Tight() {
  SimulatorConfig config;
  config.rtol = 1e-11;
  config.atol = 1e-13;
  return config;
}

TEST(LinearSystem, ContinuousOscillatorMatchesTheMatrixExponential) {
  // A damped oscillator (omega = 2, zeta = 0.1) driven by a constant u:
  //   x(t) = e^{At} x0 + A^{-1} (e^{At} - I) B u.
  const Matrix A = M(2, 2, {0.0, 1.0, -4.0, -0.4});
  const Matrix B = M(2, 1, {0.0, 1.0});
  const Matrix C = M(2, 2, {1.0, 0.0, 0.0, 1.0});
  const Matrix D = Matrix::Zero(2, 1);
  const Vector x0 = Vec({1.0, 0.5});
  const double u = 0.75;
  LinearSystem sys(A, B, C, D, 0.0, "osc", x0);
  EXPECT_FALSE(sys.is_discrete());
  EXPECT_FALSE(sys.has_feedthrough());
  EXPECT_TRUE(sys.get_output_port().feedthrough().empty());
  EXPECT_EQ(sys.num_continuous_states(), 2);
  EXPECT_EQ(sys.num_discrete_states(), 0);
  Simulator sim(sys, Tight());
  sim.get_mutable_context().FixInputPortValue(sys.u(), Vec({u}));
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.5 * k;
    sim.AdvanceTo(t);
    const Matrix E = (A * t).exp();
    const Vector expected = E * x0 + A.inverse() * (E - Matrix::Identity(2, 2)) * B * u;
    const Vector y = sys.get_output_port().Eval(sim.get_context());
    EXPECT_NEAR(y[0], expected[0], 1e-8) << "t = " << t;
    EXPECT_NEAR(y[1], expected[1], 1e-8) << "t = " << t;
  }
}

TEST(LinearSystem, OutputAndDerivativesByHandWithFeedthrough) {
  const Matrix A = M(2, 2, {-1.0, 2.0, 0.0, -3.0});
  const Matrix B = M(2, 2, {1.0, 0.0, 0.5, 2.0});
  const Matrix C = M(1, 2, {1.0, -1.0});
  const Matrix D = M(1, 2, {0.0, 4.0});
  LinearSystem sys(A, B, C, D, 0.0, "ls", Vec({1.0, 2.0}));
  EXPECT_TRUE(sys.has_feedthrough());
  EXPECT_TRUE(sys.get_output_port().HasDirectFeedthrough(sys.u()));
  auto ctx = sys.CreateDefaultContext();
  EXPECT_EQ(ctx->continuous_state(), Vec({1.0, 2.0}));  // x0
  ctx->FixInputPortValue(sys.u(), Vec({3.0, -1.0}));
  // y = (1 - 2) + 4 * (-1) = -5;  x' = [-1 + 4 + 3; -6 + 1.5 - 2].
  EXPECT_EQ(sys.get_output_port().Eval(*ctx), Vec({-5.0}));
  EXPECT_EQ(test::Derivatives(sys, *ctx), Vec({6.0, -6.5}));
  Vector y(1), xdot(2);
  EXPECT_EQ(test::CountAllocations([&] {
              sys.CalcOutput(*ctx, sys.y(), y);
              sys.CalcTimeDerivatives(*ctx, xdot);
            }),
            0);
  EXPECT_EQ(sys.A(), A);
  EXPECT_EQ(sys.B(), B);
  EXPECT_EQ(sys.C(), C);
  EXPECT_EQ(sys.D(), D);
  EXPECT_EQ(sys.period(), 0.0);
  EXPECT_EQ(sys.f0(), Vector::Zero(2));
  EXPECT_EQ(sys.y0(), Vector::Zero(1));
}

TEST(LinearSystem, PureGainWithoutState) {
  LinearSystem gain(Matrix(0, 0), Matrix(0, 2), Matrix(1, 0), M(1, 2, {2.0, 3.0}), 0.0, "gain");
  EXPECT_EQ(gain.state_size(), 0);
  EXPECT_EQ(gain.num_continuous_states(), 0);
  EXPECT_EQ(gain.get_input_port().size(), 2);
  auto ctx = gain.CreateDefaultContext();
  ctx->FixInputPortValue(gain.u(), Vec({1.0, -2.0}));
  EXPECT_EQ(gain.get_output_port().Eval(*ctx), Vec({-4.0}));
  // A discrete pure gain has no state and no update either.
  LinearSystem discrete(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), M(1, 1, {5.0}), 0.1, "dgain");
  EXPECT_TRUE(discrete.is_discrete());
  EXPECT_EQ(discrete.num_discrete_states(), 0);
  EXPECT_TRUE(discrete.periodic_discrete_updates().empty());
}

// A piecewise-constant input, constant on each [k h, (k+1) h): integers, so
// the recursion below stays exact in binary.
double StepInput(double t, double h) {
  const int k = static_cast<int>(std::floor(t / h + 1e-9));
  return static_cast<double>(k % 3) - 1.0 + (k == 4 ? 5.0 : 0.0);
}

TEST(LinearSystem, DiscreteFollowsTheHandIteratedRecursionExactly) {
  // Dyadic entries and integer inputs: every value below is exact in binary,
  // so the simulated samples equal the hand recursion bit for bit.
  const double h = 0.125;
  const Matrix A = M(2, 2, {0.5, 0.25, -0.25, 0.75});
  const Matrix B = M(2, 1, {1.0, 0.5});
  const Matrix C = M(1, 2, {1.0, -1.0});
  const Matrix D = M(1, 1, {0.25});
  const Vector x0 = Vec({1.0, 2.0});
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(1, [h](double t, VectorRef y) { y[0] = StepInput(t, h); }, "src");
  auto* sys = b.AddSystem<LinearSystem>(A, B, C, D, h, "ls", x0);
  b.Connect(src->get_output_port(), sys->get_input_port());
  b.ExportOutput(sys->get_output_port(), "y");
  auto d = b.Build();
  EXPECT_TRUE(sys->is_discrete());
  EXPECT_EQ(sys->period(), h);
  EXPECT_EQ(sys->num_discrete_states(), 4);
  ASSERT_EQ(sys->periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(sys->periodic_discrete_updates()[0].period, h);
  EXPECT_EQ(sys->periodic_discrete_updates()[0].offset, 0.0);

  Simulator sim(*d);
  Vector x = x0;  // x[k]
  for (int k = 0; k < 12; ++k) {
    const double u = StepInput(k * h, h);
    const double y_k = (C * x)(0) + D(0, 0) * u;  // the difference equation's y[k]
    sim.AdvanceTo(k * h);                          // the update at t_k has run
    EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], y_k) << "k = " << k;
    sim.AdvanceTo((k + 0.5) * h);  // held between samples
    EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], y_k) << "k = " << k;
    const Vector next = A * x + B * u;
    const Vector xd = sim.get_context().GetSubsystemContext(*sys).discrete_state();
    EXPECT_EQ(xd.head(2), x) << "k = " << k;     // x[k]
    EXPECT_EQ(xd.tail(2), next) << "k = " << k;  // x[k+1], from u(t_k)
    x = next;
  }
}

TEST(LinearSystem, DiscreteUpdateOnItsOwnContext) {
  LinearSystem sys(M(1, 1, {0.5}), M(1, 1, {2.0}), M(1, 1, {3.0}), M(1, 1, {0.0}), 0.1, "ls", Vec({4.0}));
  EXPECT_FALSE(sys.has_feedthrough());
  auto ctx = sys.CreateDefaultContext();
  EXPECT_EQ(ctx->discrete_state(), Vec({4.0, 4.0}));  // [x0; x0] before the first update
  ctx->FixInputPortValue(sys.u(), Vec({1.0}));
  EXPECT_EQ(sys.get_output_port().Eval(*ctx), Vec({12.0}));
  EXPECT_EQ(test::DiscreteUpdate(sys, *ctx), Vec({4.0, 4.0}));  // x[0] = x0, x[1] = 0.5*4 + 2*1
  ctx->get_mutable_discrete_state() = test::DiscreteUpdate(sys, *ctx);
  EXPECT_EQ(test::DiscreteUpdate(sys, *ctx), Vec({4.0, 4.0}));
  ctx->get_mutable_discrete_state() = Vec({1.0, 3.0});
  EXPECT_EQ(test::DiscreteUpdate(sys, *ctx), Vec({3.0, 3.5}));
  EXPECT_EQ(sys.get_output_port().Eval(*ctx), Vec({3.0}));  // C x[k], x[k] the first half
  Vector next(2);
  EXPECT_EQ(test::CountAllocations([&] { sys.CalcDiscreteUpdate(*ctx, next); }), 0);
}

TEST(LinearSystem, RejectsBadParameters) {
  const Matrix A = M(2, 2, {0.0, 1.0, -1.0, 0.0});
  const Matrix B = M(2, 1, {0.0, 1.0});
  const Matrix C = M(1, 2, {1.0, 0.0});
  const Matrix D = M(1, 1, {0.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ErrorOf([&] { LinearSystem(M(2, 3, {0, 0, 0, 0, 0, 0}), B, C, D, 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'A' is of shape 2x3; expected a square matrix"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, M(3, 1, {0, 0, 0}), C, D, 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'B' is of shape 3x1; expected shape 2x1 (n = rows of A "
                        "by m = columns of D)"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, M(1, 3, {0, 0, 0}), D, 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'C' is of shape 1x3; expected shape 1x2 (p = rows of D by "
                        "n = rows of A)"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, M(1, 2, {0, 0}), 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'B' is of shape 2x1; expected shape 2x2"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, Matrix(2, 0), Matrix(1, 2), Matrix(1, 0), 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'D' is of shape 1x0; expected at least one row (outputs "
                        "p) and one column (inputs m)"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(M(2, 2, {0, nan, 0, 0}), B, C, D, 0.0, "ls"); }),
              HasSubstr("LinearSystem 'ls': parameter 'A' is a 2x2 matrix with A(0, 1) = nan; expected every "
                        "entry finite"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, M(2, 1, {inf, 0}), C, D, 0.0, "ls"); }),
              HasSubstr("parameter 'B' is a 2x1 matrix with B(0, 0) = inf; expected every entry finite"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, M(1, 2, {0, -inf}), D, 0.0, "ls"); }),
              HasSubstr("parameter 'C' is a 1x2 matrix with C(0, 1) = -inf"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, M(1, 1, {nan}), 0.0, "ls"); }),
              HasSubstr("parameter 'D' is a 1x1 matrix with D(0, 0) = nan"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, D, 0.0, "ls", Vec({1.0})); }),
              HasSubstr("LinearSystem 'ls': parameter 'x0' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, D, 0.0, "ls", Vec({1.0, nan})); }),
              HasSubstr("LinearSystem 'ls': parameter 'x0' is [1, nan]; expected every entry finite"));
  for (double period : {-0.1, nan, inf}) {
    EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, D, period, "ls"); }),
                HasSubstr("LinearSystem 'ls': parameter 'period' is " + block_checks::FormatDouble(period) +
                          "; expected 0 (continuous) or a finite value > 0 (discrete)"));
  }
  EXPECT_THAT(ErrorOf([&] { LinearSystem(A, B, C, D, 0.0, "bad name"); }), HasSubstr("bad name"));
}

TEST(LinearSystem, RegistryBuildsItWithEveryParameter) {
  BlockRegistry r;
  internal::RegisterLinearBlocks(r);
  const Matrix A = M(2, 2, {0.5, 0.25, -0.25, 0.75});
  const Matrix B = M(2, 1, {1.0, 0.5});
  const Matrix C = M(3, 2, {1.0, -1.0, 0.0, 1.0, 2.0, 0.0});
  const Matrix D = M(3, 1, {0.0, 1.0, 0.0});
  auto block = r.Make("linear_system", "ls",
                      {{"A", MatrixParameter(A)},
                       {"B", MatrixParameter(B)},
                       {"C", MatrixParameter(C)},
                       {"D", MatrixParameter(D)},
                       {"x0", {1.0, 2.0}},
                       {"period", {0.5}}});
  const auto* ls = dynamic_cast<const LinearSystem*>(block.get());
  ASSERT_NE(ls, nullptr);
  EXPECT_EQ(ls->name(), "ls");
  EXPECT_EQ(ls->A(), A);
  EXPECT_EQ(ls->B(), B);
  EXPECT_EQ(ls->C(), C);
  EXPECT_EQ(ls->D(), D);
  EXPECT_EQ(ls->x0(), Vec({1.0, 2.0}));
  EXPECT_EQ(ls->period(), 0.5);
  EXPECT_EQ(ls->get_input_port().size(), 1);
  EXPECT_EQ(ls->get_output_port().size(), 3);
  EXPECT_TRUE(ls->has_feedthrough());

  // Without D (zeros: no feedthrough) and without period (continuous).
  auto cont = r.Make("linear_system", "c", {{"A", MatrixParameter(A)}, {"B", MatrixParameter(B)},
                                            {"C", MatrixParameter(C)}});
  const auto* c = dynamic_cast<const LinearSystem*>(cont.get());
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->is_discrete());
  EXPECT_EQ(c->D(), Matrix::Zero(3, 1));
  EXPECT_TRUE(c->get_output_port().feedthrough().empty());
  EXPECT_EQ(c->num_continuous_states(), 2);

  // D alone: a static gain.
  auto gain = r.Make("linear_system", "g", {{"D", MatrixParameter(M(1, 2, {2.0, 3.0}))}});
  EXPECT_EQ(gain->num_continuous_states(), 0);
  EXPECT_EQ(gain->get_input_port().size(), 2);

  EXPECT_THAT(ErrorOf([&] { r.Make("linear_system", "x", {{"A", MatrixParameter(A)}}); }),
              HasSubstr("parameter 'B' is missing"));
  EXPECT_THAT(ErrorOf([&] { r.Make("linear_system", "x", {}); }), HasSubstr("parameter 'D' is missing"));
  EXPECT_THAT(ErrorOf([&] {
                r.Make("linear_system", "x", {{"A", MatrixParameter(A)}, {"B", MatrixParameter(B)},
                                              {"C", MatrixParameter(C)}, {"period", {-1.0}}});
              }),
              HasSubstr("LinearSystem 'x': parameter 'period' is -1"));
  EXPECT_THAT(r.Describe("linear_system"), HasSubstr("input u (size 1)"));
  EXPECT_THAT(r.Describe("linear_system"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_TRUE(BlockRegistry::WithPrimitiveBlocks().Has("linear_system"));
}

}  // namespace
}  // namespace blockwork
