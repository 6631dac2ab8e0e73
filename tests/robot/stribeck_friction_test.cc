// Tests of the StribeckFriction block and its free functions (docs/model.md §3).
#include <blockwork/blocks/robot/stribeck_friction.h>

#include <blockwork/framework/context.h>

#include "support/allocation_counter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace blockwork::robot {
namespace {

TEST(StribeckFrictionModel, StaticValueAndDerivedLambda) {
  const StribeckFrictionParams p;
  EXPECT_EQ(FrictionCoefficient(p, 0.0), p.mu_s);
  EXPECT_NEAR(p.lambda(), 1.6, 1e-15);  // k μ_c + ρ/k, docs/model.md §3
  // μ_c = λ/k − ρ/k² (the paper's eq. 5 relation).
  EXPECT_NEAR(p.lambda() / p.k - p.rho / (p.k * p.k), p.mu_c, 1e-15);
}

TEST(StribeckFrictionModel, KnownValues) {
  const StribeckFrictionParams p;
  // s = 0.1: 0.15 + 0.01 + 0.05 e^(−1).
  EXPECT_NEAR(FrictionCoefficient(p, 0.1), 0.16 + 0.05 * std::exp(-1.0), 1e-15);
  // The Stribeck dip: the minimum of μ(s) lies at s* = ln(k²(μ_s−μ_c)/ρ)/k, below μ_s.
  const double s_star = std::log(p.k * p.k * (p.mu_s - p.mu_c) / p.rho) / p.k;
  const double mu_star = FrictionCoefficient(p, s_star);
  EXPECT_LT(mu_star, FrictionCoefficient(p, s_star - 0.01));
  EXPECT_LT(mu_star, FrictionCoefficient(p, s_star + 0.01));
  EXPECT_LT(mu_star, p.mu_s);
}

TEST(StribeckFrictionModel, ApproachesCoulombPlusViscousAtHighSpeed) {
  const StribeckFrictionParams p;
  for (double s : {2.0, 5.0, 10.0}) {
    const double asymptote = p.mu_c + p.rho / p.k * s;
    EXPECT_NEAR(FrictionCoefficient(p, s), asymptote, 0.05 * std::exp(-p.k * s) + 1e-15) << s;
    EXPECT_GE(FrictionCoefficient(p, s), asymptote);  // the decaying part is positive
  }
  EXPECT_GT(FrictionCoefficient(p, 2.0), 0.35);
  EXPECT_NEAR(FrictionCoefficient(p, 2.0), 0.35, 1e-9);
}

TEST(StribeckFrictionModel, ClosedFormSolvesTheDifferentialForm) {
  // Integrate dμ/dt = ṡ (λ + ρ s − k μ), μ(0) = μ_s, with RK4 along a speed
  // profile that rises, falls back to zero and rises again, and compare with
  // the closed form at every step.
  const StribeckFrictionParams p;
  const double lambda = p.lambda();
  const double w = 2.0 * M_PI;
  auto s = [&](double t) { return 0.25 * (1.0 - std::cos(w * t)) + 0.05 * t * t; };
  auto sdot = [&](double t) { return 0.25 * w * std::sin(w * t) + 0.1 * t; };
  auto f = [&](double t, double mu) { return sdot(t) * (lambda + p.rho * s(t) - p.k * mu); };
  double mu = p.mu_s, t = 0.0, max_err = 0.0, max_change = 0.0;
  const double h = 1e-4;
  for (int n = 0; n < 20000; ++n) {
    const double k1 = f(t, mu), k2 = f(t + h / 2, mu + h / 2 * k1);
    const double k3 = f(t + h / 2, mu + h / 2 * k2), k4 = f(t + h, mu + h * k3);
    mu += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
    max_err = std::max(max_err, std::abs(mu - FrictionCoefficient(p, s(t))));
    max_change = std::max(max_change, std::abs(mu - p.mu_s));
  }
  EXPECT_LE(max_err, 1e-10);
  EXPECT_GT(max_change, 0.02);  // the profile explores the dip and the viscous rise
}

TEST(StribeckFrictionModel, ClosedFormSlopeIsTheDifferentialFormsRightHandSide) {
  const StribeckFrictionParams p;
  const double h = 1e-6;
  for (double s : {0.001, 0.05, 0.2, 0.5, 1.5}) {
    const double slope = (FrictionCoefficient(p, s + h) - FrictionCoefficient(p, s - h)) / (2 * h);
    EXPECT_NEAR(slope, p.lambda() + p.rho * s - p.k * FrictionCoefficient(p, s), 1e-8) << s;
  }
}

class StribeckFrictionBlockTest : public ::testing::Test {
 protected:
  void Set(const StribeckFriction& b, Context& c, double nu, double f_n) {
    (void)b;
    c.FixInputPortValue("xd", Vector(Eigen::Vector2d(nu, 0.37)));  // ẏ must not matter
    c.FixInputPortValue("F_n", Vector(Eigen::Vector2d(0.0, f_n)));
  }
};

TEST_F(StribeckFrictionBlockTest, PortsFeedthroughAndWitnesses) {
  StribeckFriction tanh_block;
  EXPECT_EQ(tanh_block.params().sign_mode, SignMode::kTanh);  // the nominal scenario
  const InputPortIndex xd = tanh_block.get_input_port("xd").index();
  const InputPortIndex F_n = tanh_block.get_input_port("F_n").index();
  EXPECT_EQ(tanh_block.get_output_port("F_t").size(), 2);
  EXPECT_EQ(tanh_block.get_output_port("mu").size(), 1);
  EXPECT_TRUE(tanh_block.get_output_port("F_t").HasDirectFeedthrough(xd));
  EXPECT_TRUE(tanh_block.get_output_port("F_t").HasDirectFeedthrough(F_n));
  EXPECT_TRUE(tanh_block.get_output_port("mu").HasDirectFeedthrough(xd));
  EXPECT_FALSE(tanh_block.get_output_port("mu").HasDirectFeedthrough(F_n));
  EXPECT_TRUE(tanh_block.witness_functions().empty());

  StribeckFrictionParams p;
  p.sign_mode = SignMode::kExact;
  StribeckFriction exact(p);
  ASSERT_EQ(exact.witness_functions().size(), 1u);
  EXPECT_EQ(exact.witness_functions()[0].direction, CrossingDirection::kBoth);
  auto ctx = exact.CreateDefaultContext();
  Set(exact, *ctx, 0.02, -2.0);
  EXPECT_EQ(exact.CalcWitnessValue(*ctx, 0), 0.02);
  Set(exact, *ctx, -0.001, -2.0);
  EXPECT_EQ(exact.CalcWitnessValue(*ctx, 0), -0.001);
}

TEST_F(StribeckFrictionBlockTest, ForceHasTheSignOfSlidingVelocity) {
  // f_t is the force of the tool on the surface, along ν; the surface pushes
  // the tool with −f_t, against its motion.
  StribeckFrictionParams p;
  p.sign_mode = SignMode::kExact;
  StribeckFriction b(p);
  auto ctx = b.CreateDefaultContext();
  for (double nu : {0.1, -0.1, 0.004, -0.3}) {
    Set(b, *ctx, nu, -2.0);
    const Vector F = b.get_output_port("F_t").Eval(*ctx);
    const double mu = FrictionCoefficient(p, std::abs(nu));
    EXPECT_NEAR(F(0), mu * 2.0 * (nu > 0 ? 1 : -1), 1e-15) << nu;
    EXPECT_EQ(F(1), 0.0);
    // Tool on surface: along the motion; so the surface's force on the tool,
    // -F, dissipates power -F·ν = -μ |f_n| |ν|.
    EXPECT_GT(F(0) * nu, 0.0);
    EXPECT_NEAR(-F(0) * nu, -mu * 2.0 * std::abs(nu), 1e-15) << nu;
    EXPECT_NEAR(b.get_output_port("mu").Eval(*ctx)(0), mu, 1e-15);
  }
  // The normal load is |f_n|: the sign of f_n does not flip the friction.
  Set(b, *ctx, 0.1, 2.0);
  EXPECT_GT(b.get_output_port("F_t").Eval(*ctx)(0), 0.0);
  // No load, no friction; no motion, no friction (exact sign).
  Set(b, *ctx, 0.1, 0.0);
  EXPECT_EQ(b.get_output_port("F_t").Eval(*ctx)(0), 0.0);
  Set(b, *ctx, 0.0, -2.0);
  EXPECT_EQ(b.get_output_port("F_t").Eval(*ctx)(0), 0.0);
  EXPECT_EQ(b.get_output_port("mu").Eval(*ctx)(0), p.mu_s);
}

TEST_F(StribeckFrictionBlockTest, TanhAgreesWithExactAwayFromZeroAndIsSmoothThroughIt) {
  StribeckFrictionParams pe;
  pe.sign_mode = SignMode::kExact;
  StribeckFriction exact(pe);
  StribeckFriction smooth;  // tanh, ε_v = 1e-3
  auto ce = exact.CreateDefaultContext();
  auto cs = smooth.CreateDefaultContext();
  auto ft = [&](const StribeckFriction& b, Context& c, double nu) {
    Set(b, c, nu, -2.0);
    return b.get_output_port("F_t").Eval(c)(0);
  };
  for (double nu : {0.02, -0.05, 0.5}) {
    EXPECT_NEAR(ft(smooth, *cs, nu), ft(exact, *ce, nu), 1e-12) << nu;
  }
  // At ν = ε_v the regularized force is tanh(1) = 76 % of the exact one.
  EXPECT_NEAR(ft(smooth, *cs, 1e-3) / ft(exact, *ce, 1e-3), std::tanh(1.0), 1e-14);
  // Odd and continuous through zero.
  EXPECT_EQ(ft(smooth, *cs, 0.0), 0.0);
  EXPECT_NEAR(ft(smooth, *cs, 1e-9), -ft(smooth, *cs, -1e-9), 1e-20);
  EXPECT_LT(std::abs(ft(smooth, *cs, 1e-9)), 1e-6);
  // While the exact force jumps by 2 μ_s w.
  EXPECT_NEAR(ft(exact, *ce, 1e-12) - ft(exact, *ce, -1e-12), 2 * 0.2 * 2.0, 1e-9);
}

TEST(StribeckFrictionValidation, RejectsInconsistentParameters) {
  auto message = [](StribeckFrictionParams p) {
    try {
      StribeckFriction b(p, "fr");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(StribeckFrictionParams()), "");
  StribeckFrictionParams p;
  p.mu_s = 0.1;  // below μ_c
  std::string m = message(p);
  EXPECT_NE(m.find("StribeckFriction 'fr'"), std::string::npos) << m;
  EXPECT_NE(m.find("mu_s"), std::string::npos) << m;
  p = StribeckFrictionParams();
  p.k = 0.0;
  EXPECT_NE(message(p).find("'k'"), std::string::npos);
  p = StribeckFrictionParams();
  p.eps_v = -1e-3;
  EXPECT_NE(message(p).find("eps_v"), std::string::npos);
  p = StribeckFrictionParams();
  p.mu_c = -0.1;
  EXPECT_NE(message(p).find("mu_c"), std::string::npos);
  p = StribeckFrictionParams();
  p.rho = -1.0;
  EXPECT_NE(message(p).find("rho"), std::string::npos);
  p = StribeckFrictionParams();
  p.mu_s = p.mu_c;  // no Stribeck dip: allowed
  EXPECT_EQ(message(p), "");
}

TEST_F(StribeckFrictionBlockTest, EvaluationDoesNotAllocate) {
  StribeckFrictionParams p;
  p.sign_mode = SignMode::kExact;
  StribeckFriction b(p);
  auto ctx = b.CreateDefaultContext();
  Set(b, *ctx, 0.1, -2.0);
  Vector F(2), mu(1);
  double w = 0.0;
  const long n = test::CountAllocations([&] {
    b.CalcOutput(*ctx, b.get_output_port("F_t").index(), F);
    b.CalcOutput(*ctx, b.get_output_port("mu").index(), mu);
    w = b.CalcWitnessValue(*ctx, 0);
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(F(0), 0.0);
  EXPECT_EQ(w, 0.1);
}

}  // namespace
}  // namespace blockwork::robot
