// Tests of JointTorqueController (docs/model.md §6, paper eqs. 27–33).
#include <blockwork/blocks/robot/joint_torque_controller.h>

#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluation_allocations.h"

#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::robot {
namespace {

TEST(JointTorqueController, ValidatesParameters) {
  auto error = [](const JointTorqueControllerParams& p) {
    return test::ErrorOf([&] { JointTorqueController c(p, "jtc"); });
  };
  JointTorqueControllerParams p;
  p.phi_j = -1.0;
  EXPECT_EQ(error(p), "JointTorqueController 'jtc': parameter 'phi_j' is -1; expected a finite value >= 0");
  p = {};
  p.a_hat = Vec2(0.012, 0.0);
  EXPECT_EQ(error(p),
            "JointTorqueController 'jtc': parameter 'a_hat' is [0.012, 0]; "
            "expected every entry finite and > 0 (entry 1 is not)");
  p = {};
  p.d_h(0) = -0.1;  // a bound may be 0, not negative
  EXPECT_EQ(error(p),
            "JointTorqueController 'jtc': parameter 'd_h' is [-0.1, 0.22]; "
            "expected every entry finite and >= 0 (entry 0 is not)");
  p = {};
  p.d_h.setZero();
  p.p_j.setZero();
  p.phi_j = 0.0;  // exact sign is a setting
  EXPECT_EQ(error(p), "(no error)");
}

TEST(JointTorqueController, Feedthrough) {
  JointTorqueController c;
  const OutputPort& u = c.get_output_port("u");
  for (int i = 0; i < c.num_input_ports(); ++i) EXPECT_TRUE(u.HasDirectFeedthrough(InputPortIndex(i)));
  const OutputPort& s = c.get_output_port("s");
  EXPECT_TRUE(s.HasDirectFeedthrough(c.tau_j_port()));
  EXPECT_TRUE(s.HasDirectFeedthrough(c.tau_j_dot_port()));
  EXPECT_TRUE(s.HasDirectFeedthrough(c.tau_md_port()));
  EXPECT_TRUE(s.HasDirectFeedthrough(c.tau_md_dot_port()));
  EXPECT_FALSE(s.HasDirectFeedthrough(c.tau_md_ddot_port()));
  EXPECT_FALSE(s.HasDirectFeedthrough(c.qdd_port()));
  EXPECT_EQ(c.num_continuous_states(), 0);
}

struct Inputs {
  Vec2 tau_j{30.0, -12.0}, tau_j_dot{4.0, 7.0}, tau_md{29.5, -12.2}, tau_md_dot{5.0, 6.0},
      tau_md_ddot{-40.0, 25.0}, qdd{2.0, -3.0};
};

/// The controller's own context with `in` on its inputs.
std::unique_ptr<Context> ContextWith(const JointTorqueController& ctrl, const Inputs& in) {
  auto c = ctrl.CreateDefaultContext();
  c->FixInputPortValue(ctrl.tau_j_port(), in.tau_j);
  c->FixInputPortValue(ctrl.tau_j_dot_port(), in.tau_j_dot);
  c->FixInputPortValue(ctrl.tau_md_port(), in.tau_md);
  c->FixInputPortValue(ctrl.tau_md_dot_port(), in.tau_md_dot);
  c->FixInputPortValue(ctrl.tau_md_ddot_port(), in.tau_md_ddot);
  c->FixInputPortValue(ctrl.qdd_port(), in.qdd);
  return c;
}

Vec2 EvalU(const JointTorqueController& ctrl, const Inputs& in) {
  return ctrl.get_output_port(ctrl.u_port()).Eval(*ContextWith(ctrl, in));
}

// The paper's law (30) with the Â τ̈_md term of docs/model.md §6 and G_J of eq. (33),
// written out by hand with the given switching function.
Vec2 HandLaw(const Inputs& in, double (*sw)(double s, double phi), double phi) {
  Vec2 u;
  for (int i = 0; i < 2; ++i) {
    const double e = in.tau_j(i) - in.tau_md(i);
    const double ed = in.tau_j_dot(i) - in.tau_md_dot(i);
    const double s = ed + 200.0 * e;
    const double g = 0.22 * std::abs(in.qdd(i)) + 2.2e-3 * (std::abs(in.tau_md_ddot(i)) + 200.0 * std::abs(ed)) +
                     10.0 + 200.0;
    u(i) = in.tau_j(i) + 1.2 * in.qdd(i) + 0.012 * in.tau_md_ddot(i) - 0.012 * 200.0 * ed - 250.0 * s -
           g * sw(s, phi);
  }
  return u;
}
double Sign(double s, double) { return s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0); }
double Sat(double s, double phi) { return std::max(-1.0, std::min(1.0, s / phi)); }

TEST(JointTorqueController, SmallBoundaryLayerMatchesSignLaw) {
  const Inputs in;  // s = [99, −41]: far outside any small boundary layer
  JointTorqueControllerParams p;
  p.phi_j = 0.0;
  const Vec2 u_sign = EvalU(JointTorqueController(p), in);
  const Vec2 hand = HandLaw(in, &Sign, 0.0);
  EXPECT_NEAR(u_sign(0), hand(0), 1e-9 * std::abs(hand(0)));
  EXPECT_NEAR(u_sign(1), hand(1), 1e-9 * std::abs(hand(1)));
  p.phi_j = 1e-9;
  const Vec2 u_small = EvalU(JointTorqueController(p), in);
  EXPECT_EQ(u_small(0), u_sign(0));
  EXPECT_EQ(u_small(1), u_sign(1));

  // Inside the layer (φ_J = 1, |s| < 1) the switching term is linear in s.
  Inputs near = in;
  near.tau_md = near.tau_j - Vec2(0.002, -0.003);  // e = [0.002, −0.003]
  near.tau_md_dot = near.tau_j_dot - Vec2(0.1, 0.2);  // ė = [0.1, 0.2]: s = [0.5, −0.4]
  p.phi_j = 1.0;
  const Vec2 u_layer = EvalU(JointTorqueController(p), near);
  const Vec2 hand_layer = HandLaw(near, &Sat, 1.0);
  EXPECT_NEAR(u_layer(0), hand_layer(0), 1e-10 * std::abs(hand_layer(0)));
  EXPECT_NEAR(u_layer(1), hand_layer(1), 1e-10 * std::abs(hand_layer(1)));
}

// Flexible subsystem alone: link motion q(t) is prescribed, the motor obeys
// H_m θ̈ + τ_j = u with τ_j = K_j (θ − q). True H_m = 1, K_j = 100 (A = 0.01);
// the controller uses Ĥ_m = 1.2, Â = 0.012 (the defaults, docs/model.md §6).
constexpr double kH = 1.0, kK = 100.0;
Vec2 LinkQ(double t) { return Vec2(0.3 * std::sin(3.0 * t), -0.2 * std::sin(2.0 * t)); }
Vec2 LinkQd(double t) { return Vec2(0.9 * std::cos(3.0 * t), -0.4 * std::cos(2.0 * t)); }
Vec2 LinkQdd(double t) { return Vec2(-2.7 * std::sin(3.0 * t), 0.8 * std::sin(2.0 * t)); }
Vec2 TauMd(double t) { return Vec2(20.0 + 5.0 * std::sin(2.0 * t), 10.0 - 3.0 * std::cos(3.0 * t)); }
Vec2 TauMdDot(double t) { return Vec2(10.0 * std::cos(2.0 * t), 9.0 * std::sin(3.0 * t)); }
Vec2 TauMdDdot(double t) { return Vec2(-20.0 * std::sin(2.0 * t), 27.0 * std::cos(3.0 * t)); }

class MotorSpring final : public LeafSystem {
 public:
  explicit MotorSpring(const Vector& x0) : LeafSystem("motor") {
    u_ = DeclareInputPort("u", 2);
    DeclareVectorOutputPort("tau_j", 2, Feedthrough::None(), [](const Context& c, VectorRef y) {
      y = kK * (c.continuous_state().head(2) - LinkQ(c.time()));
    });
    DeclareVectorOutputPort("tau_j_dot", 2, Feedthrough::None(), [](const Context& c, VectorRef y) {
      y = kK * (c.continuous_state().tail(2) - LinkQd(c.time()));
    });
    DeclareContinuousState(x0);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef d) const override {
    const Vec2 tau_j = kK * (c.continuous_state().head(2) - LinkQ(c.time()));
    d.head(2) = c.continuous_state().tail(2);
    d.tail(2) = (Vec2(c.input(u_)) - tau_j) / kH;
  }
  InputPortIndex u_;
};

TEST(JointTorqueController, TracksSmoothTorqueWithSlidingVariableInBoundaryLayer) {
  JointTorqueControllerParams p;  // φ_J = 1
  DiagramBuilder b("torque_loop");
  const double e0 = 0.5;  // initial torque error [N m]
  Vector x0(4);
  x0.head(2) = LinkQ(0.0) + (TauMd(0.0) + Vec2::Constant(e0)) / kK;
  x0.tail(2) = LinkQd(0.0) + TauMdDot(0.0) / kK;  // ė_τ(0) = 0, s(0) = Λ_J e0 = 100
  auto* motor = b.AddSystem<MotorSpring>(x0);
  auto* ctrl = b.AddSystem<JointTorqueController>(p, "ctrl");
  using WF = TimeFunctionSource::WritingFunction;
  auto* md = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = TauMd(t); }), "md");
  auto* mdd = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = TauMdDot(t); }), "mdd");
  auto* mddd = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = TauMdDdot(t); }), "mddd");
  auto* qdd = b.AddSystem<TimeFunctionSource>(2, WF([](double t, VectorRef y) { y = LinkQdd(t); }), "qdd");
  b.Connect(motor->get_output_port("tau_j"), ctrl->get_input_port("tau_j"));
  b.Connect(motor->get_output_port("tau_j_dot"), ctrl->get_input_port("tau_j_dot"));
  b.Connect(md->get_output_port(), ctrl->get_input_port("tau_md"));
  b.Connect(mdd->get_output_port(), ctrl->get_input_port("tau_md_dot"));
  b.Connect(mddd->get_output_port(), ctrl->get_input_port("tau_md_ddot"));
  b.Connect(qdd->get_output_port(), ctrl->get_input_port("qdd"));
  b.Connect(ctrl->get_output_port("u"), motor->get_input_port("u"));
  auto d = b.Build();

  SimulatorConfig config;  // BDF: the s dynamics are fast (rate ~ (P_J + G_J/φ_J)/A ≈ 5e4)
  config.rtol = 1e-8;
  config.atol = 1e-10;
  config.max_step = 1e-3;
  Simulator sim(*d, config);
  // Inside the layer A ṡ = −(P_J + G_J/φ_J) s + d_unc with
  // d_unc = (Ĥ_m − H_m) q̈ + (Â − A)(τ̈_md − Λ_J ė_τ), and since the s dynamics
  // are ~100× faster than q̈, τ̈_md vary, |s| ≤ max|d_unc| / (P_J + (T_m + N_J)/φ_J)
  // (G_J ≥ T_m + N_J). Then ė_τ = −Λ_J e_τ + s gives |e_τ| ≤ max|s| / Λ_J.
  const double t_reach = 0.05, t_track = 0.15;
  double max_s_after = 0, max_d = 0, max_e_after = 0;
  sim.set_monitor([&](const Context& root) {
    const Context& cc = root.GetSubsystemContext(*ctrl);
    const Vec2 s = ctrl->get_output_port("s").Eval(cc);
    const double t = root.time();
    const Vec2 ed = Vec2(cc.input(ctrl->tau_j_dot_port())) - TauMdDot(t);
    const Vec2 e = Vec2(cc.input(ctrl->tau_j_port())) - TauMd(t);
    const Vec2 d_unc = (1.2 - kH) * LinkQdd(t) + (0.012 - kH / kK) * (TauMdDdot(t) - 200.0 * ed);
    if (t >= t_reach) {
      max_s_after = std::max(max_s_after, s.cwiseAbs().maxCoeff());
      max_d = std::max(max_d, d_unc.cwiseAbs().maxCoeff());
    }
    if (t >= t_track) max_e_after = std::max(max_e_after, e.cwiseAbs().maxCoeff());
    return MonitorStatus::Continue();
  });
  sim.Initialize();
  const double s_initial =
      ctrl->get_output_port("s").Eval(sim.get_context().GetSubsystemContext(*ctrl)).cwiseAbs().maxCoeff();
  const SimulationResult r = sim.AdvanceTo(3.0);
  ASSERT_FALSE(r.stopped_early) << r.stop_reason;
  EXPECT_NEAR(s_initial, 200.0 * e0, 1e-9);  // started far outside the layer
  EXPECT_LT(max_s_after, p.phi_j);           // entered the boundary layer and stayed
  const double s_bound = max_d / (250.0 + (10.0 + 200.0) / p.phi_j);
  EXPECT_LE(max_s_after, 1.1 * s_bound) << "max_d " << max_d;
  EXPECT_GT(max_d, 0.1);  // the uncertainty is really exercised
  // e_τ(t_track) ≤ e0 e^(−Λ_J (t_track − t_reach)) + |s|/Λ_J; the first term is 1e-9.
  EXPECT_LE(max_e_after, 1.1 * max_s_after / 200.0 + 1e-8) << max_e_after;
}


using test::CountEvaluationAllocations;

TEST(JointTorqueController, EvaluationDoesNotAllocate) {
  JointTorqueController ctrl;
  auto c = ContextWith(ctrl, Inputs{});
  EXPECT_EQ(CountEvaluationAllocations(ctrl, *c), 0);
}

}  // namespace
}  // namespace blockwork::robot
