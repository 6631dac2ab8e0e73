#include <blockwork/blocks/gain.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/framework/diagram_builder.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Gain, MatrixGain) {
  Matrix K(2, 3);
  K << 1, 2, 3,
       4, 5, 6;
  Gain g(K, "g");
  EXPECT_EQ(g.get_input_port().size(), 3);
  EXPECT_EQ(g.get_output_port().size(), 2);
  EXPECT_TRUE(g.get_output_port().HasDirectFeedthrough(g.u()));
  auto ctx = g.CreateDefaultContext();
  ctx->FixInputPortValue(g.u(), Vec({1.0, -1.0, 2.0}));
  EXPECT_EQ(g.get_output_port().Eval(*ctx), Vec({1 - 2 + 6, 4 - 5 + 12}));
  EXPECT_EQ(g.GetGain(*ctx), K);
}

TEST(Gain, ScalarGainStoresOneNumber) {
  Gain g(-2.5, 3, "g");
  EXPECT_TRUE(g.is_scalar());
  EXPECT_TRUE(g.get_output_port().HasDirectFeedthrough(g.u()));
  auto ctx = g.CreateDefaultContext();
  EXPECT_EQ(ctx->numeric_parameter(g.gain_parameter()).size(), 1);
  ctx->FixInputPortValue(g.u(), Vec({1.0, 2.0, -4.0}));
  EXPECT_EQ(g.get_output_port().Eval(*ctx), Vec({-2.5, -5.0, 10.0}));
  EXPECT_EQ(g.GetGain(*ctx), -2.5 * Matrix::Identity(3, 3));
}

TEST(Gain, SweepChangesTheGainInTheContextWithoutRebuilding) {
  DiagramBuilder b("d");
  auto* c = b.AddSystem<Constant>(Vec({1.0, 2.0}), "c");
  Matrix K(1, 2);
  K << 1, 1;
  auto* g = b.AddSystem<Gain>(K, "g");
  b.Connect(c->get_output_port(), g->get_input_port());
  b.ExportOutput(g->get_output_port(), "y");
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  for (double k : {0.5, 2.0, -3.0}) {
    Matrix Kk(1, 2);
    Kk << k, 10 * k;
    g->SetGain(*ctx, Kk);  // root context: the block finds its own
    EXPECT_DOUBLE_EQ(d->get_output_port().Eval(*ctx)[0], k * 1.0 + 10 * k * 2.0);
  }
  EXPECT_THAT(ErrorOf([&] { g->SetGain(*ctx, Matrix::Ones(2, 2)); }),
              HasSubstr("Gain 'g': parameter 'gain' is a 2 x 2 matrix; expected a 1 x 2 matrix"));
  Gain s(2.0, 2, "s");
  auto sctx = s.CreateDefaultContext();
  EXPECT_THAT(ErrorOf([&] { s.SetGain(*sctx, Matrix::Ones(2, 2)); }),
              HasSubstr("expected a 1 x 1 matrix (the scalar form stores one number)"));
  s.SetGain(*sctx, Matrix::Constant(1, 1, 3.0));
  sctx->FixInputPortValue(s.u(), Vec({1.0, 2.0}));
  EXPECT_EQ(s.get_output_port().Eval(*sctx), Vec({3.0, 6.0}));
  // The setter validates like the constructor: no NaN or Inf gain.
  EXPECT_EQ(ErrorOf([&] { s.SetGain(*sctx, Matrix::Constant(1, 1, NAN)); }),
            "Gain 's': parameter 'gain' is [nan]; expected every entry finite (entry 0 is not)");
  EXPECT_THAT(ErrorOf([&] { g->SetGain(*ctx, Matrix::Constant(1, 2, INFINITY)); }), HasSubstr("expected every entry finite"));
  EXPECT_EQ(s.get_output_port().Eval(*sctx), Vec({3.0, 6.0}));  // unchanged by the refused values
}

TEST(Gain, EvaluationDoesNotAllocate) {
  Gain m(Matrix::Constant(4, 3, 0.5), "m");
  Gain s(3.0, 4, "s");
  auto mc = m.CreateDefaultContext();
  auto sc = s.CreateDefaultContext();
  mc->FixInputPortValue(m.u(), Vec({1.0, 2.0, 3.0}));
  sc->FixInputPortValue(s.u(), Vec({1.0, 2.0, 3.0, 4.0}));
  Vector ym(4), ys(4);
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 100; ++i) {
      m.CalcOutput(*mc, m.y(), ym);
      s.CalcOutput(*sc, s.y(), ys);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(ym, Vector::Constant(4, 3.0));
  EXPECT_EQ(ys, Vec({3.0, 6.0, 9.0, 12.0}));
}

TEST(Gain, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { Gain(Matrix(0, 2), "g"); }),
              HasSubstr("Gain 'g': parameter 'K' is 0 x 2; expected a matrix with at least one row and one column"));
  EXPECT_THAT(ErrorOf([] { Gain(1.0, 0, "g"); }), HasSubstr("Gain 'g': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { Gain(std::numeric_limits<double>::infinity(), 1, "g"); }),
              HasSubstr("Gain 'g': parameter 'k' is [inf]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([] { Gain(Matrix::Constant(1, 1, std::numeric_limits<double>::quiet_NaN()), "g"); }),
              HasSubstr("Gain 'g': parameter 'K' is [nan]; expected every entry finite"));
}

}  // namespace
}  // namespace blockwork
