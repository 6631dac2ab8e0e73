#include <blockwork/blocks/sources/sine.h>

#include <blockwork/blocks/block_library.h>

#include "blocks/block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

Vector At(const System& s, OutputPortIndex port, double t) {
  auto ctx = s.CreateDefaultContext();
  ctx->SetTime(t);
  return s.get_output_port(port).Eval(*ctx);
}

TEST(Sine, OutputsTheWaveAndItsDerivatives) {
  const Vector a = Vec({2.0, -0.5}), w = Vec({3.0, 2.0 * M_PI * 5.0}), p = Vec({0.25, -1.0}), b = Vec({1.0, 0.0});
  Sine sine(a, w, p, b, "sine");
  EXPECT_EQ(sine.size(), 2);
  EXPECT_EQ(sine.num_input_ports(), 0);
  EXPECT_EQ(sine.num_output_ports(), 3);
  EXPECT_EQ(sine.get_output_port(sine.y()).name(), "y");
  EXPECT_EQ(sine.get_output_port(sine.ydot()).name(), "ydot");
  EXPECT_EQ(sine.get_output_port(sine.yddot()).name(), "yddot");
  for (OutputPortIndex port : {sine.y(), sine.ydot(), sine.yddot()})
    EXPECT_TRUE(sine.get_output_port(port).feedthrough().empty());
  EXPECT_TRUE(sine.time_breakpoints().empty());
  for (double t : {0.0, 0.1, 1.7, 12.5}) {
    const Vector y = At(sine, sine.y(), t), yd = At(sine, sine.ydot(), t), ydd = At(sine, sine.yddot(), t);
    for (int i = 0; i < 2; ++i) {
      EXPECT_DOUBLE_EQ(y[i], a[i] * std::sin(w[i] * t + p[i]) + b[i]) << t;
      EXPECT_DOUBLE_EQ(yd[i], a[i] * w[i] * std::cos(w[i] * t + p[i])) << t;
      EXPECT_DOUBLE_EQ(ydd[i], -a[i] * w[i] * w[i] * std::sin(w[i] * t + p[i])) << t;
    }
    // The derivatives are those of y: central differences (error ~ h^2 |y'''| / 6).
    const double h = 1e-5;
    const Vector fd = (At(sine, sine.y(), t + h) - At(sine, sine.y(), t - h)) / (2 * h);
    const Vector fdd = (At(sine, sine.ydot(), t + h) - At(sine, sine.ydot(), t - h)) / (2 * h);
    for (int i = 0; i < 2; ++i) {
      const double scale = std::abs(a[i]) * w[i] * w[i] * w[i];
      EXPECT_NEAR(fd[i], yd[i], 1e-9 * scale + 1e-9) << t;
      EXPECT_NEAR(fdd[i], ydd[i], 1e-9 * scale * w[i] + 1e-9) << t;
    }
  }
  Sine unit;  // sin(t)
  EXPECT_EQ(At(unit, unit.y(), 0.5)[0], std::sin(0.5));
  Sine three(1.0, 2.0, 0.5, -1.0, 3, "three");
  EXPECT_EQ(At(three, three.y(), 0.0), Vector::Constant(3, std::sin(0.5) - 1.0));
}

TEST(Sine, RejectsBadParameters) {
  EXPECT_THAT(ErrorOf([] { Sine(Vector(0), Vector(0), Vector(0), Vector(0), "s"); }),
              HasSubstr("Sine 's': parameter 'amplitude' is empty; expected at least one entry"));
  EXPECT_THAT(ErrorOf([] { Sine(Vec({1, 2}), Vec({1}), Vec({0, 0}), Vec({0, 0}), "s"); }),
              HasSubstr("Sine 's': parameter 'frequency' is of size 1; expected size 2"));
  EXPECT_THAT(ErrorOf([] { Sine(Vec({1}), Vec({1}), Vec({0, 0}), Vec({0}), "s"); }),
              HasSubstr("Sine 's': parameter 'phase' is of size 2; expected size 1"));
  EXPECT_THAT(ErrorOf([] { Sine(Vec({1}), Vec({1}), Vec({0}), Vector(0), "s"); }),
              HasSubstr("Sine 's': parameter 'bias' is of size 0; expected size 1"));
  EXPECT_THAT(ErrorOf([] { Sine(1.0, INFINITY, 0.0, 0.0, 1, "s"); }),
              HasSubstr("Sine 's': parameter 'frequency' is [inf]"));
  EXPECT_THAT(ErrorOf([] { Sine(NAN, 1.0, 0.0, 0.0, 1, "s"); }), HasSubstr("Sine 's': parameter 'amplitude' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Sine(1.0, 1.0, NAN, 0.0, 1, "s"); }), HasSubstr("Sine 's': parameter 'phase' is [nan]"));
  EXPECT_THAT(ErrorOf([] { Sine(1.0, 1.0, 0.0, INFINITY, 1, "s"); }), HasSubstr("Sine 's': parameter 'bias' is [inf]"));
  EXPECT_THAT(ErrorOf([] { Sine(1.0, 1.0, 0.0, 0.0, 0, "s"); }), HasSubstr("Sine 's': parameter 'size' is 0"));
}

TEST(Sine, RegistryBuildsItWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterSourceBlocks(registry);
  auto block = registry.Make("sine", "s", {{"amplitude", {2}}, {"frequency", {3, 4}}, {"phase", {0.5}}, {"bias", {1}}});
  auto* sine = dynamic_cast<Sine*>(block.get());
  ASSERT_NE(sine, nullptr);
  EXPECT_EQ(sine->amplitude(), Vec({2, 2}));
  EXPECT_EQ(sine->frequency(), Vec({3, 4}));
  EXPECT_EQ(sine->phase(), Vec({0.5, 0.5}));
  EXPECT_EQ(sine->bias(), Vec({1, 1}));
  EXPECT_EQ(registry.Make("sine", "s", {{"size", {5}}})->get_output_port(OutputPortIndex(2)).size(), 5);
  const std::string describe = registry.Describe("sine");
  EXPECT_THAT(describe, HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(describe, HasSubstr("output ydot (size 1) reads no input"));
  EXPECT_THAT(describe, HasSubstr("output yddot (size 1) reads no input"));
}

TEST(Sine, EvaluationAllocatesNothing) {
  Sine block(Vec({1.0, 2.0}), Vec({3.0, 4.0}), Vec({0.0, 1.0}), Vec({0.5, 0.0}), "s");
  auto ctx = block.CreateDefaultContext();
  ctx->SetTime(0.3);
  Vector y(2);
  EXPECT_EQ(test::CountAllocations([&] {
              block.CalcOutput(*ctx, block.y(), y);
              block.CalcOutput(*ctx, block.ydot(), y);
              block.CalcOutput(*ctx, block.yddot(), y);
            }),
            0);
}

}  // namespace
}  // namespace blockwork
