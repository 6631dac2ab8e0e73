// Tests of the FlexibleJointArm block (docs/model.md §1, §9): ports and
// feedthrough, the equations of motion in residual form, the static start of
// §9, and energy conservation of the unforced, undamped arm.
#include <blockwork/blocks/robot/flexible_joint_arm.h>

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/context.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/evaluate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace blockwork::robot {
namespace {

Vector V2(double a, double b) { return Vector(Vec2(a, b)); }

// A state away from every special pose, moving.
FlexibleJointArmParams MovingParams(double g0) {
  FlexibleJointArmParams p;
  p.geometry.g0 = g0;
  p.q0 = Vec2(0.3, 0.5);
  p.qd0 = Vec2(0.5, -1.0);
  p.theta0 = p.q0 + Vec2(0.2, -0.1);
  p.thetad0 = Vec2(0.3, 0.0);
  return p;
}

TEST(FlexibleJointArmTest, PortsAndStateAreAsSpecified) {
  FlexibleJointArm arm;
  EXPECT_EQ(arm.num_continuous_states(), 8);
  ASSERT_EQ(arm.num_input_ports(), 2);
  EXPECT_EQ(arm.get_input_port("u").size(), 2);
  EXPECT_EQ(arm.get_input_port("F_s").size(), 2);
  const char* outputs[] = {"q", "qd", "qdd", "theta", "thetad", "tau_j", "x", "xd", "xdd", "tau_j_dot"};
  ASSERT_EQ(arm.num_output_ports(), 10);
  for (const char* name : outputs) EXPECT_EQ(arm.get_output_port(name).size(), 2) << name;
}

TEST(FlexibleJointArmTest, OnlyAccelerationsFeedThroughAndOnlyFromForce) {
  FlexibleJointArm arm;
  const InputPortIndex u = arm.get_input_port("u").index();
  const InputPortIndex F_s = arm.get_input_port("F_s").index();
  for (int k = 0; k < arm.num_output_ports(); ++k) {
    const OutputPort& port = arm.get_output_port(OutputPortIndex(k));
    const bool is_acc = port.name() == "qdd" || port.name() == "xdd";
    EXPECT_FALSE(port.HasDirectFeedthrough(u)) << port.name();
    EXPECT_EQ(port.HasDirectFeedthrough(F_s), is_acc) << port.name();
    EXPECT_EQ(port.feedthrough().size(), is_acc ? 1u : 0u) << port.name();
  }
}

TEST(FlexibleJointArmTest, AccelerationOutputsDependOnForceNotOnMotorTorque) {
  // The declaration must be true of the computation too.
  FlexibleJointArm arm(MovingParams(9.81));
  auto ctx = arm.CreateDefaultContext();
  ctx->FixInputPortValue("u", V2(0, 0));
  ctx->FixInputPortValue("F_s", V2(0, 0));
  const Vector qdd0 = arm.get_output_port("qdd").Eval(*ctx);
  const Vector xdd0 = arm.get_output_port("xdd").Eval(*ctx);
  ctx->FixInputPortValue("u", V2(50, -30));
  EXPECT_EQ(arm.get_output_port("qdd").Eval(*ctx), qdd0);
  EXPECT_EQ(arm.get_output_port("xdd").Eval(*ctx), xdd0);
  ctx->FixInputPortValue("F_s", V2(1, -2));
  EXPECT_GT((arm.get_output_port("qdd").Eval(*ctx) - qdd0).norm(), 1e-3);
  EXPECT_GT((arm.get_output_port("xdd").Eval(*ctx) - xdd0).norm(), 1e-3);
}

TEST(FlexibleJointArmTest, DerivativesSatisfyTheEquationsOfMotion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const ArmGeometry g;
  FlexibleJointArmParams p;
  p.Hm = Vec2(1.3, 0.7);
  p.Kj = Vec2(120, 80);
  FlexibleJointArm arm(p);
  auto ctx = arm.CreateDefaultContext();
  for (int n = 0; n < 50; ++n) {
    Vector x(8);
    for (int i = 0; i < 8; ++i) x(i) = 3.0 * d(rng);
    const Vec2 u(20 * d(rng), 20 * d(rng)), F(5 * d(rng), 5 * d(rng));
    ctx->get_mutable_continuous_state() = x;
    ctx->FixInputPortValue("u", Vector(u));
    ctx->FixInputPortValue("F_s", Vector(F));
    const Vector xdot = test::Derivatives(arm, *ctx);
    const Vec2 q = x.segment<2>(0), qd = x.segment<2>(2), th = x.segment<2>(4);
    const Vec2 tau_j = p.Kj.cwiseProduct(th - q);
    EXPECT_EQ(Vec2(xdot.segment<2>(0)), qd);
    EXPECT_EQ(Vec2(xdot.segment<2>(4)), Vec2(x.segment<2>(6)));
    const Vec2 qdd = xdot.segment<2>(2), thdd = xdot.segment<2>(6);
    // Residual form of docs/model.md §1, independent of how the block solves for q̈.
    const Vec2 link = MassMatrix(g, q) * qdd + CoriolisMatrix(g, q, qd) * qd + Gravity(g, q) -
                      tau_j + Jacobian(g, q).transpose() * F;
    EXPECT_LE(link.norm(), 1e-10 * (1 + tau_j.norm())) << "sample " << n;
    EXPECT_LE((p.Hm.cwiseProduct(thdd) + tau_j - u).norm(), 1e-12 * (1 + tau_j.norm()));
    // Outputs agree with the state and with the derivatives.
    EXPECT_LE((arm.get_output_port("qdd").Eval(*ctx) - Vector(qdd)).norm(), 1e-14 * (1 + qdd.norm()));
    EXPECT_LE((arm.get_output_port("tau_j").Eval(*ctx) - Vector(tau_j)).norm(), 1e-14 * tau_j.norm());
    EXPECT_LE((arm.get_output_port("x").Eval(*ctx) - Vector(ForwardKinematics(g, q))).norm(), 1e-15);
  }
}

TEST(FlexibleJointArmTest, TaskSpaceOutputsAreTimeDerivativesOfEachOther) {
  // ẋ and ẍ checked against central differences of x and ẋ along the flow.
  FlexibleJointArm arm(MovingParams(9.81));
  auto ctx = arm.CreateDefaultContext();
  ctx->FixInputPortValue("u", V2(10, -5));
  ctx->FixInputPortValue("F_s", V2(0.5, -2));
  const Vector x0 = ctx->continuous_state();
  const Vector xdot = test::Derivatives(arm, *ctx);
  const Vector xd = arm.get_output_port("xd").Eval(*ctx);
  const Vector xdd = arm.get_output_port("xdd").Eval(*ctx);
  const double h = 1e-6;
  auto eval_at = [&](double s, const char* port) {
    ctx->get_mutable_continuous_state() = x0 + s * xdot;
    Vector y = arm.get_output_port(port).Eval(*ctx);
    ctx->get_mutable_continuous_state() = x0;
    return y;
  };
  EXPECT_LE((xd - (eval_at(h, "x") - eval_at(-h, "x")) / (2 * h)).norm(), 1e-8);
  EXPECT_LE((xdd - (eval_at(h, "xd") - eval_at(-h, "xd")) / (2 * h)).norm(), 1e-6 * (1 + xdd.norm()));
}

TEST(FlexibleJointArmTest, SpecInitialConditionIsAnEquilibriumWithHeldTorque) {
  const FlexibleJointArmParams p = FlexibleJointArm::SpecInitialCondition();
  EXPECT_NEAR(p.q0(0), -1.5206548625, 1e-10);
  EXPECT_NEAR(p.q0(1), 1.6246501056, 1e-10);
  EXPECT_EQ(p.qd0, Vec2::Zero());
  EXPECT_EQ(p.thetad0, Vec2::Zero());
  FlexibleJointArm arm(p);
  auto ctx = arm.CreateDefaultContext();
  ctx->FixInputPortValue("u", V2(0, 0));  // tau_j does not read u
  const Vector tau_j = arm.get_output_port("tau_j").Eval(*ctx);
  EXPECT_NEAR(tau_j(0), 64.5497, 1e-4);  // G(q0), docs/model.md §9
  EXPECT_NEAR(tau_j(1), 55.6149, 1e-4);
  ctx->FixInputPortValue("u", tau_j);
  ctx->FixInputPortValue("F_s", V2(0, 0));
  const Vector xdot = test::Derivatives(arm, *ctx);
  EXPECT_LE(xdot.lpNorm<Eigen::Infinity>(), 1e-9) << xdot.transpose();
  const Vector x = arm.get_output_port("x").Eval(*ctx);
  EXPECT_NEAR(x(0), 0.40, 1e-14);
  EXPECT_NEAR(x(1), -0.40, 1e-14);  // on the surface, not inside it
  EXPECT_LE(arm.get_output_port("xdd").Eval(*ctx).norm(), 1e-9);
  // And it is not an equilibrium without the held torque.
  ctx->FixInputPortValue("u", V2(0, 0));
  EXPECT_GT(test::Derivatives(arm, *ctx).norm(), 10.0);
}

// Fixed-step RK4 on the block's own derivatives: independent of the simulator.
TEST(FlexibleJointArmTest, EnergyIsConservedUnderRk4WithoutGravityInputOrContact) {
  for (double g0 : {0.0, 9.81}) {
    FlexibleJointArm arm(MovingParams(g0));
    auto ctx = arm.CreateDefaultContext();
    ctx->FixInputPortValue("u", V2(0, 0));
    ctx->FixInputPortValue("F_s", V2(0, 0));
    const Vector x_start = ctx->continuous_state();
    const double E0 = arm.Energy(x_start);
    auto f = [&](const Vector& x) {
      ctx->get_mutable_continuous_state() = x;
      return test::Derivatives(arm, *ctx);
    };
    Vector x = x_start;
    const double h = 1e-4;
    double max_drift = 0.0;
    for (int n = 0; n < 20000; ++n) {  // 2 s
      const Vector k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      max_drift = std::max(max_drift, std::abs(arm.Energy(x) - E0));
    }
    // The scale is the kinetic + spring energy, not the (arbitrary) gravity zero.
    FlexibleJointArm free_arm(MovingParams(0.0));
    const double scale = free_arm.Energy(x_start);
    EXPECT_LE(max_drift, 1e-8 * scale) << "g0 = " << g0;
    EXPECT_GT((x - x_start).norm(), 0.5) << "the arm must actually move";
  }
}

TEST(FlexibleJointArmTest, EnergyIsConservedBySimulatorOverTwoSeconds) {
  FlexibleJointArm arm(MovingParams(0.0));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(arm, config);
  Context& ctx = sim.get_mutable_context();
  ctx.FixInputPortValue("u", V2(0, 0));
  ctx.FixInputPortValue("F_s", V2(0, 0));
  const Vector x_start = ctx.continuous_state();
  const double E0 = arm.Energy(x_start);
  double max_rel = 0.0;
  sim.set_monitor([&](const Context& c) {
    max_rel = std::max(max_rel, std::abs(arm.Energy(c.continuous_state()) - E0) / E0);
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(2.0);
  EXPECT_FALSE(r.stopped_early) << r.stop_reason;
  EXPECT_DOUBLE_EQ(sim.get_context().time(), 2.0);
  const Vector x_end = sim.get_context().continuous_state();
  EXPECT_LE(std::abs(arm.Energy(x_end) - E0) / E0, 1e-6);
  EXPECT_LE(max_rel, 1e-6);
  EXPECT_GT((x_end - x_start).norm(), 0.5);
  EXPECT_GT(sim.stats().steps, 10);
}

TEST(FlexibleJointArmTest, ValidationNamesBlockAndParameter) {
  auto message = [](FlexibleJointArmParams p) {
    try {
      FlexibleJointArm arm(p, "my_arm");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FlexibleJointArmParams p;
  p.Hm = Vec2(1.0, 0.0);
  std::string m = message(p);
  EXPECT_NE(m.find("FlexibleJointArm"), std::string::npos) << m;
  EXPECT_NE(m.find("my_arm"), std::string::npos) << m;
  EXPECT_NE(m.find("Hm"), std::string::npos) << m;
  p = FlexibleJointArmParams();
  p.Kj = Vec2(-1.0, 100.0);
  EXPECT_NE(message(p).find("Kj"), std::string::npos);
  p = FlexibleJointArmParams();
  p.geometry.m1 = 0.0;
  m = message(p);
  EXPECT_NE(m.find("m1"), std::string::npos) << m;
  EXPECT_NE(m.find("my_arm"), std::string::npos) << m;
  p = FlexibleJointArmParams();
  p.q0(0) = std::nan("");
  EXPECT_NE(message(p).find("q0"), std::string::npos);
  EXPECT_EQ(message(FlexibleJointArmParams()), "");
}

TEST(FlexibleJointArmTest, EvaluationDoesNotAllocate) {
  FlexibleJointArm arm(MovingParams(9.81));
  auto ctx = arm.CreateDefaultContext();
  ctx->FixInputPortValue("u", V2(1, 2));
  ctx->FixInputPortValue("F_s", V2(0.5, -2));
  Vector y(2), xdot(8);
  const long n = test::CountAllocations([&] {
    for (int k = 0; k < arm.num_output_ports(); ++k) arm.CalcOutput(*ctx, OutputPortIndex(k), y);
    arm.CalcTimeDerivatives(*ctx, xdot);
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(xdot.norm(), 0.0);
}

}  // namespace
}  // namespace blockwork::robot

namespace blockwork::robot {
namespace {

TEST(FlexibleJointArmTest, TauJDotIsTheSpringRate) {
  FlexibleJointArmParams p;
  p.Kj = Vec2(120.0, 80.0);
  p.qd0 = Vec2(0.3, -0.2);
  p.thetad0 = Vec2(1.1, 0.5);
  FlexibleJointArm arm(p);
  auto context = arm.CreateDefaultContext();
  Vector out(2);
  arm.CalcOutput(*context, arm.get_output_port("tau_j_dot").index(), out);
  // τ̇_j = K_j (θ̇ − q̇): 120 (1.1 − 0.3), 80 (0.5 + 0.2).
  EXPECT_EQ(out(0), 120.0 * (1.1 - 0.3));
  EXPECT_EQ(out(1), 80.0 * (0.5 - (-0.2)));
  EXPECT_TRUE(arm.get_output_port("tau_j_dot").feedthrough().empty());
}

}  // namespace
}  // namespace blockwork::robot
