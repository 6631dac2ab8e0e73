#include <blockwork/blocks/linear/transfer_function.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "blocks/block_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

// Simulates `tf` (continuous) with a unit step input and compares its output
// with `expected(t)` at a few times.
void ExpectStepResponse(const TransferFunction& tf, const std::function<double(double)>& expected) {
  SimulatorConfig config;
  config.rtol = 1e-11;
  config.atol = 1e-13;
  Simulator sim(tf, config);
  sim.get_mutable_context().FixInputPortValue(tf.u(), Vec({1.0}));
  sim.Initialize();
  EXPECT_NEAR(tf.get_output_port().Eval(sim.get_context())[0], expected(0.0), 1e-12) << "t = 0";
  for (double t : {0.05, 0.3, 1.0, 2.5, 5.0, 8.0}) {
    sim.AdvanceTo(t);
    EXPECT_NEAR(tf.get_output_port().Eval(sim.get_context())[0], expected(t), 1e-8) << "t = " << t;
  }
}

TEST(TransferFunction, FirstOrderLagStepResponse) {
  TransferFunction tf(Vec({1.0}), Vec({1.0, 1.0}), 0.0, "lag");
  EXPECT_EQ(tf.state_size(), 1);
  EXPECT_FALSE(tf.has_feedthrough());
  EXPECT_TRUE(tf.get_output_port().feedthrough().empty());
  ExpectStepResponse(tf, [](double t) { return 1.0 - std::exp(-t); });
}

TEST(TransferFunction, SecondOrderStepResponse) {
  const double w = 2.0, z = 0.3, wd = w * std::sqrt(1.0 - z * z);
  TransferFunction tf(Vec({w * w}), Vec({1.0, 2.0 * z * w, w * w}), 0.0, "second_order");
  EXPECT_EQ(tf.state_size(), 2);
  ExpectStepResponse(tf, [=](double t) {
    return 1.0 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t));
  });
}

TEST(TransferFunction, BiproperHasFeedthroughAndIsNormalized) {
  // (4 s + 6) / (2 s + 2) = 2 + 1/(s + 1): step response 3 - e^{-t}, D = 4/2.
  TransferFunction tf(Vec({4.0, 6.0}), Vec({2.0, 2.0}), 0.0, "biproper");
  EXPECT_TRUE(tf.has_feedthrough());
  EXPECT_TRUE(tf.get_output_port().HasDirectFeedthrough(tf.u()));
  EXPECT_EQ(tf.D()(0, 0), 2.0);
  EXPECT_EQ(tf.num(), Vec({2.0, 3.0}));
  EXPECT_EQ(tf.den(), Vec({1.0, 1.0}));
  ExpectStepResponse(tf, [](double t) { return 3.0 - std::exp(-t); });
}

TEST(TransferFunction, ControllableCanonicalForm) {
  // (s + 5) / (s^2 + 3 s + 2): A = [-3 -2; 1 0], B = [1; 0], C = [1 5], D = 0.
  TransferFunction tf(Vec({1.0, 5.0}), Vec({1.0, 3.0, 2.0}), 0.0, "tf");
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << -3, -2, 1, 0;
  B << 1, 0;
  C << 1, 5;
  EXPECT_EQ(tf.A(), A);
  EXPECT_EQ(tf.B(), B);
  EXPECT_EQ(tf.C(), C);
  EXPECT_EQ(tf.D(), Matrix::Zero(1, 1));
  EXPECT_EQ(tf.num(), Vec({0.0, 1.0, 5.0}));
  // Biproper (2 s^2 + s + 1) / (s^2 + 3 s + 2) = 2 + (-5 s - 3) / den.
  TransferFunction bi(Vec({2.0, 1.0, 1.0}), Vec({1.0, 3.0, 2.0}), 0.0, "bi");
  Matrix Cb(1, 2);
  Cb << -5, -3;
  EXPECT_EQ(bi.C(), Cb);
  EXPECT_EQ(bi.D()(0, 0), 2.0);
  // Leading zeros of num are dropped: 0 s + 3 over s + 1 is proper.
  TransferFunction zeros(Vec({0.0, 0.0, 3.0}), Vec({1.0, 1.0}), 0.0, "zeros");
  EXPECT_EQ(zeros.num(), Vec({0.0, 3.0}));
  // A constant den: a pure gain without state.
  TransferFunction gain(Vec({3.0}), Vec({2.0}), 0.0, "gain");
  EXPECT_EQ(gain.state_size(), 0);
  EXPECT_EQ(gain.num_continuous_states(), 0);
  auto ctx = gain.CreateDefaultContext();
  ctx->FixInputPortValue(gain.u(), Vec({4.0}));
  EXPECT_EQ(gain.get_output_port().Eval(*ctx), Vec({6.0}));
}

// Simulates the discrete `tf` on a diagram with input u(t_k) = input[k] and
// returns its output sampled at each t_k = k * period.
std::vector<double> DiscreteSamples(const Vector& num, const Vector& den, double h, const std::vector<double>& u) {
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1,
      [h, u](double t, VectorRef y) {
        const auto k = static_cast<size_t>(std::floor(t / h + 1e-9));
        y[0] = u[std::min(k, u.size() - 1)];
      },
      "src");
  auto* tf = b.AddSystem<TransferFunction>(num, den, h, "tf");
  EXPECT_TRUE(tf->is_discrete());
  b.Connect(src->get_output_port(), tf->get_input_port());
  b.ExportOutput(tf->get_output_port(), "y");
  auto d = b.Build();
  Simulator sim(*d);
  std::vector<double> y;
  for (size_t k = 0; k < u.size(); ++k) {
    sim.AdvanceTo(static_cast<double>(k) * h);
    y.push_back(d->get_output_port().Eval(sim.get_context())[0]);
  }
  return y;
}

const std::vector<double> kInput = {1, 1, 1, -2, 0, 3, 1, 1, -1, 0, 0, 2, 5, 1};

TEST(TransferFunction, DiscreteFirstOrderFollowsTheDifferenceEquation) {
  // 0.5 / (z - 0.75): y[k] = 0.75 y[k-1] + 0.5 u[k-1], y[0] = 0.
  const std::vector<double> y = DiscreteSamples(Vec({0.5}), Vec({1.0, -0.75}), 0.1, kInput);
  double expected = 0.0;
  for (size_t k = 0; k < kInput.size(); ++k) {
    EXPECT_NEAR(y[k], expected, 1e-13) << "k = " << k;
    expected = 0.75 * expected + 0.5 * kInput[k];
  }
}

TEST(TransferFunction, DiscreteBiproperFollowsTheDifferenceEquation) {
  // (2 z + 1) / (2 z - 0.5) = (z + 0.5) / (z - 0.25):
  //   y[k] = 0.25 y[k-1] + u[k] + 0.5 u[k-1].
  const std::vector<double> y = DiscreteSamples(Vec({2.0, 1.0}), Vec({2.0, -0.5}), 0.1, kInput);
  double y_prev = 0.0, u_prev = 0.0;
  for (size_t k = 0; k < kInput.size(); ++k) {
    const double expected = 0.25 * y_prev + kInput[k] + 0.5 * u_prev;
    EXPECT_NEAR(y[k], expected, 1e-13) << "k = " << k;
    y_prev = expected;
    u_prev = kInput[k];
  }
}

TEST(TransferFunction, DiscreteSecondOrderFollowsTheDifferenceEquation) {
  // (0.5 z + 0.25) / (z^2 - 0.5 z + 0.125):
  //   y[k] = 0.5 y[k-1] - 0.125 y[k-2] + 0.5 u[k-1] + 0.25 u[k-2].
  const std::vector<double> y = DiscreteSamples(Vec({0.5, 0.25}), Vec({1.0, -0.5, 0.125}), 0.05, kInput);
  double y1 = 0.0, y2 = 0.0, u1 = 0.0, u2 = 0.0;
  for (size_t k = 0; k < kInput.size(); ++k) {
    const double expected = 0.5 * y1 - 0.125 * y2 + 0.5 * u1 + 0.25 * u2;
    EXPECT_NEAR(y[k], expected, 1e-13) << "k = " << k;
    y2 = y1;
    y1 = expected;
    u2 = u1;
    u1 = kInput[k];
  }
}

TEST(TransferFunction, RejectsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ErrorOf([] { TransferFunction(Vec({1.0, 0.0, 0.0}), Vec({1.0, 1.0}), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'num' is [1, 0, 0] (degree 2); expected degree <= 1, "
                        "the degree of den (a proper function)"));
  EXPECT_THAT(ErrorOf([] { TransferFunction(Vec({1.0}), Vec({0.0, 1.0}), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'den' is [0, 1]; expected a non-zero leading "
                        "coefficient"));
  EXPECT_THAT(ErrorOf([] { TransferFunction(Vector(), Vec({1.0, 1.0}), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'num' is empty; expected at least one coefficient"));
  EXPECT_THAT(ErrorOf([] { TransferFunction(Vec({1.0}), Vector(), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'den' is empty; expected at least one coefficient"));
  EXPECT_THAT(ErrorOf([&] { TransferFunction(Vec({nan}), Vec({1.0, 1.0}), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'num' is [nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([&] { TransferFunction(Vec({1.0}), Vec({1.0, nan}), 0.0, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'den' is [1, nan]; expected every entry finite"));
  EXPECT_THAT(ErrorOf([] { TransferFunction(Vec({1.0}), Vec({1.0, 1.0}), -0.5, "tf"); }),
              HasSubstr("TransferFunction 'tf': parameter 'period' is -0.5; expected 0 (continuous) or a finite "
                        "value > 0 (discrete)"));
  EXPECT_THAT(ErrorOf([] {
                TransferFunction(Vec({1.0}), Vector::Ones(TransferFunction::kMaxOrder + 2), 0.0, "tf");
              }),
              HasSubstr("TransferFunction 'tf': parameter 'den' is of degree 1025; expected degree <= 1024"));
}

TEST(TransferFunction, RegistryBuildsItWithEveryParameter) {
  BlockRegistry r;
  internal::RegisterLinearBlocks(r);
  auto block = r.Make("transfer_function", "tf", {{"num", {2.0, 1.0}}, {"den", {2.0, -0.5}}, {"period", {0.1}}});
  const auto* tf = dynamic_cast<const TransferFunction*>(block.get());
  ASSERT_NE(tf, nullptr);
  EXPECT_EQ(tf->num(), Vec({1.0, 0.5}));
  EXPECT_EQ(tf->den(), Vec({1.0, -0.25}));
  EXPECT_EQ(tf->period(), 0.1);
  EXPECT_TRUE(tf->get_output_port().HasDirectFeedthrough(tf->u()));
  auto cont = r.Make("transfer_function", "c", {{"num", {1.0}}, {"den", {1.0, 3.0, 2.0}}});
  const auto* c = dynamic_cast<const TransferFunction*>(cont.get());
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->is_discrete());
  EXPECT_EQ(c->num_continuous_states(), 2);
  EXPECT_THAT(ErrorOf([&] { r.Make("transfer_function", "x", {{"num", {1.0}}}); }),
              HasSubstr("missing parameter 'den'"));
  EXPECT_THAT(ErrorOf([&] { r.Make("transfer_function", "x", {{"num", {1.0, 1.0}}, {"den", {1.0}}}); }),
              HasSubstr("TransferFunction 'x': parameter 'num' is [1, 1] (degree 1); expected degree <= 0"));
  const std::string describe = r.Describe("transfer_function");
  EXPECT_THAT(describe, HasSubstr("input u (size 1)"));
  EXPECT_THAT(describe, HasSubstr("output y (size 1) reads no input"));
}

}  // namespace
}  // namespace blockwork
