// Tests of the switching functions (blocks/robot/switching.h): values at and
// around the switch, the boundary layer and the sign modes.
#include <blockwork/blocks/robot/switching.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork::robot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// std::tanh evaluated at run time, by libm as in switching.cc: with a
// constant argument the compiler may fold it with a differently rounded tanh.
double RuntimeTanh(double x) {
  volatile double v = x;
  return std::tanh(v);
}

TEST(Switching, SignIsZeroAtZeroAndForNaN) {
  EXPECT_EQ(Sign(0.3), 1.0);
  EXPECT_EQ(Sign(1e-300), 1.0);
  EXPECT_EQ(Sign(-1e-12), -1.0);
  EXPECT_EQ(Sign(-kInf), -1.0);
  EXPECT_EQ(Sign(0.0), 0.0);
  EXPECT_EQ(Sign(-0.0), 0.0);
  EXPECT_FALSE(std::signbit(Sign(-0.0)));  // +0, not −0: no switching term at all
  EXPECT_EQ(Sign(kNaN), 0.0);
}

TEST(Switching, SaturateIsLinearInsideTheLayerAndClampedOutside) {
  // Inside: exactly x/φ (one division, nothing else).
  EXPECT_EQ(Saturate(0.25, 0.5), 0.5);
  EXPECT_EQ(Saturate(-0.3, 1.0), -0.3);
  EXPECT_EQ(Saturate(1e-4, 1e-3), 1e-4 / 1e-3);
  EXPECT_EQ(Saturate(0.7, 3.0), 0.7 / 3.0);
  // The layer's edges and beyond.
  EXPECT_EQ(Saturate(1e-3, 1e-3), 1.0);
  EXPECT_EQ(Saturate(-1e-3, 1e-3), -1.0);
  EXPECT_EQ(Saturate(99.0, 1.0), 1.0);
  EXPECT_EQ(Saturate(-41.0, 1.0), -1.0);
  EXPECT_EQ(Saturate(kInf, 1.0), 1.0);
  // Signed zero and NaN pass through the division unchanged.
  EXPECT_TRUE(std::signbit(Saturate(-0.0, 1.0)));
  EXPECT_TRUE(std::isnan(Saturate(kNaN, 1.0)));
}

TEST(Switching, SaturateWithoutLayerIsTheSign) {
  EXPECT_EQ(Saturate(0.0, 0.0), 0.0);  // s = 0 with the exact sign: no switching term
  EXPECT_EQ(Saturate(-3.0, 0.0), -1.0);
  EXPECT_EQ(Saturate(1e-300, 0.0), 1.0);
  EXPECT_EQ(Saturate(2.0, kNaN), 1.0);  // not φ > 0: the sign
  // A small layer is the sign for |x| ≥ φ.
  EXPECT_EQ(Saturate(99.0, 1e-9), Saturate(99.0, 0.0));
  EXPECT_EQ(Saturate(-41.0, 1e-9), Saturate(-41.0, 0.0));
}

TEST(Switching, SignFunctionModes) {
  EXPECT_EQ(SignFunction(SignMode::kExact, 0.3, 1e-3), 1.0);
  EXPECT_EQ(SignFunction(SignMode::kExact, -1e-12, 1e-3), -1.0);
  EXPECT_EQ(SignFunction(SignMode::kExact, 0.0, 1e-3), 0.0);
  EXPECT_EQ(SignFunction(SignMode::kTanh, 0.0, 1e-3), 0.0);
  // tanh of exactly ν/ε_v.
  EXPECT_EQ(SignFunction(SignMode::kTanh, 1e-3, 1e-3), RuntimeTanh(1.0));
  EXPECT_EQ(SignFunction(SignMode::kTanh, -2e-3, 1e-3), -RuntimeTanh(2.0));
  EXPECT_EQ(SignFunction(SignMode::kTanh, 3.7e-4, 1e-3), RuntimeTanh(3.7e-4 / 1e-3));
  EXPECT_NEAR(SignFunction(SignMode::kTanh, 3.7e-4, 1e-3), 0.35399, 1e-5);
  // Far from zero the regularization is invisible.
  EXPECT_NEAR(SignFunction(SignMode::kTanh, 0.02, 1e-3), 1.0, 1e-15);
  EXPECT_NEAR(SignFunction(SignMode::kTanh, -0.02, 1e-3), -1.0, 1e-15);
}

}  // namespace
}  // namespace blockwork::robot
