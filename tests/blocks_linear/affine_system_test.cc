#include <blockwork/blocks/linear/affine_system.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "blocks/block_test_util.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

Matrix M1(double v) { return Matrix::Constant(1, 1, v); }

TEST(AffineSystem, ContinuousScalarMatchesTheClosedForm) {
  // dx/dt = -2 x + u + 3, y = 0.5 x + 0 u + 1, x(0) = 4, u = 1:
  //   x(t) = 2 + 2 e^{-2t}, y = 0.5 x + 1.
  AffineSystem sys(M1(-2.0), M1(1.0), Vec({3.0}), M1(0.5), M1(0.0), Vec({1.0}), 0.0, "aff", Vec({4.0}));
  EXPECT_FALSE(sys.has_feedthrough());
  EXPECT_TRUE(sys.get_output_port().feedthrough().empty());
  EXPECT_EQ(sys.f0(), Vec({3.0}));
  EXPECT_EQ(sys.y0(), Vec({1.0}));
  SimulatorConfig config;
  config.rtol = 1e-11;
  config.atol = 1e-13;
  Simulator sim(sys, config);
  sim.get_mutable_context().FixInputPortValue(sys.u(), Vec({1.0}));
  for (double t : {0.1, 0.5, 1.0, 2.0, 4.0}) {
    sim.AdvanceTo(t);
    const double x = 2.0 + 2.0 * std::exp(-2.0 * t);
    EXPECT_NEAR(sys.get_output_port().Eval(sim.get_context())[0], 0.5 * x + 1.0, 1e-9) << "t = " << t;
  }
}

TEST(AffineSystem, OutputAndDerivativesByHand) {
  Matrix A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << -1, 0, 1, -2;
  B << 1, 0;
  C << 1, 1;
  D << 2;
  AffineSystem sys(A, B, Vec({0.5, -0.5}), C, D, Vec({10.0}), 0.0, "aff", Vec({1.0, 3.0}));
  EXPECT_TRUE(sys.get_output_port().HasDirectFeedthrough(sys.u()));
  auto ctx = sys.CreateDefaultContext();
  ctx->FixInputPortValue(sys.u(), Vec({2.0}));
  EXPECT_EQ(sys.get_output_port().Eval(*ctx), Vec({18.0}));          // 1 + 3 + 2*2 + 10
  EXPECT_EQ(test::Derivatives(sys, *ctx), Vec({1.5, -5.5}));          // [-1 + 2 + 0.5; 1 - 6 - 0.5]
}

TEST(AffineSystem, DiscreteFollowsTheHandIteratedRecursion) {
  // x[k+1] = 0.5 x[k] + u + 1, y = 2 x[k] - u - 3, u(t) = t (sampled at t_k = k/4).
  const double h = 0.25;
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y[0] = t; }, "src");
  auto* sys = b.AddSystem<AffineSystem>(M1(0.5), M1(1.0), Vec({1.0}), M1(2.0), M1(-1.0), Vec({-3.0}), h, "aff",
                                        Vec({8.0}));
  b.Connect(src->get_output_port(), sys->get_input_port());
  b.ExportOutput(sys->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  double x = 8.0;
  for (int k = 0; k < 10; ++k) {
    const double t = k * h;
    sim.AdvanceTo(t);
    EXPECT_EQ(d->get_output_port().Eval(sim.get_context())[0], 2.0 * x - t - 3.0) << "k = " << k;
    x = 0.5 * x + t + 1.0;
  }
}

TEST(AffineSystem, RejectsBadOffsets) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(-1), M1(1), Vec({1.0, 2.0}), M1(1), M1(0), Vector(), 0.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'f0' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(-1), M1(1), Vector(), M1(1), M1(0), Vec({1.0, 2.0}), 0.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'y0' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(-1), M1(1), Vec({nan}), M1(1), M1(0), Vector(), 0.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'f0' is [nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(-1), M1(1), Vector(), M1(1), M1(0), Vec({nan}), 0.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'y0' is [nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(nan), M1(1), Vector(), M1(1), M1(0), Vector(), 0.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'A' is a 1x1 matrix with A(0, 0) = nan"));
  EXPECT_THAT(ErrorOf([&] { AffineSystem(M1(-1), M1(1), Vector(), M1(1), M1(0), Vector(), -2.0, "aff"); }),
              HasSubstr("AffineSystem 'aff': parameter 'period' is -2; expected 0 (continuous)"));
}

TEST(AffineSystem, RegistryBuildsItWithEveryParameter) {
  BlockRegistry r;
  internal::RegisterLinearBlocks(r);
  Matrix A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << -1, 0, 1, -2;
  B << 1, 0;
  C << 1, 1;
  D << 2;
  auto block = r.Make("affine_system", "aff",
                      {{"A", MatrixParameter(A)},
                       {"B", MatrixParameter(B)},
                       {"C", MatrixParameter(C)},
                       {"D", MatrixParameter(D)},
                       {"f0", {0.5, -0.5}},
                       {"y0", {10.0}},
                       {"x0", {1.0, 3.0}},
                       {"period", {0.25}}});
  const auto* aff = dynamic_cast<const AffineSystem*>(block.get());
  ASSERT_NE(aff, nullptr);
  EXPECT_EQ(aff->A(), A);
  EXPECT_EQ(aff->B(), B);
  EXPECT_EQ(aff->C(), C);
  EXPECT_EQ(aff->D(), D);
  EXPECT_EQ(aff->f0(), Vec({0.5, -0.5}));
  EXPECT_EQ(aff->y0(), Vec({10.0}));
  EXPECT_EQ(aff->x0(), Vec({1.0, 3.0}));
  EXPECT_EQ(aff->period(), 0.25);
  EXPECT_TRUE(aff->is_discrete());
  EXPECT_TRUE(aff->get_output_port().HasDirectFeedthrough(aff->u()));
  // D alone with y0: y = D u + y0.
  auto map = r.Make("affine_system", "map", {{"D", MatrixParameter(M1(3.0))}, {"y0", {1.0}}});
  auto ctx = map->CreateDefaultContext();
  ctx->FixInputPortValue(InputPortIndex(0), Vec({2.0}));
  EXPECT_EQ(map->get_output_port().Eval(*ctx), Vec({7.0}));
  EXPECT_THAT(ErrorOf([&] {
                r.Make("affine_system", "x", {{"D", MatrixParameter(M1(3.0))}, {"f0", {1.0}}});
              }),
              HasSubstr("AffineSystem 'x': parameter 'f0' is of size 1; expected size 0"));
  EXPECT_THAT(r.Describe("affine_system"), HasSubstr("input u (size 1)"));
}

}  // namespace
}  // namespace blockwork
