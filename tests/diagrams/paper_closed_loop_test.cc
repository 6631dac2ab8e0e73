// The paper's closed loop: it builds (per-port feedthrough, no algebraic
// loop), every ablation builds by rewiring, and the structure is what
// diagrams/paper_closed_loop.h says.
#include <blockwork/diagrams/paper_closed_loop.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

#include <set>

namespace blockwork::diagrams {
namespace {

std::set<std::string> LeafNames(const Diagram& d) {
  std::set<std::string> names;
  for (const LeafSystem* leaf : d.leaves()) names.insert(leaf->path_name());
  return names;
}

// Every handle of a ClosedLoop with the path it stands for in the built diagram.
std::vector<std::pair<const System*, std::string>> Handles(const ClosedLoop& l) {
  return {{l.plant, "robot_environment"},
          {l.controller, "controller"},
          {l.arm, "robot_environment/arm"},
          {l.friction, "robot_environment/friction"},
          {l.rigid, "controller/rigid_controller"},
          {l.joint_torque, "controller/joint_torque_controller"},
          {l.observer, "controller/observer"},
          {l.mrac, "controller/friction_mrac"},
          {l.logger, "trace_logger"}};
}

// Each handle is null or the live block at its path. A handle to a freed
// block fails here (path_name() reads it: AddressSanitizer reports the
// use after free; without it the address test fails).
void ExpectHandlesNullOrLive(const ClosedLoop& l, const std::set<std::string>& expected_null) {
  for (const auto& [handle, path] : Handles(l)) {
    if (handle != nullptr) {
      EXPECT_EQ(handle->path_name(), "paper_closed_loop/" + path);
    }
    if (expected_null.count(path)) {
      EXPECT_EQ(handle, nullptr) << path;
    } else {
      ASSERT_NE(handle, nullptr) << path;
      EXPECT_EQ(handle, &l.diagram->GetSystemByPath(path)) << path;
    }
  }
}

TEST(PaperClosedLoop, NominalBuildsWithNestedPlantAndController) {
  ClosedLoop loop = BuildClosedLoop(ClosedLoopOptions::Defaults());
  ASSERT_NE(loop.diagram, nullptr);
  EXPECT_EQ(loop.diagram->name(), "paper_closed_loop");
  EXPECT_EQ(loop.diagram->GetSubsystemByName("robot_environment").is_diagram(), true);
  EXPECT_EQ(loop.diagram->GetSubsystemByName("controller").is_diagram(), true);
  // State: arm 8, rigid p̂ 5, τ_md filter 4, observer 4, MRAC 4.
  EXPECT_EQ(loop.diagram->num_continuous_states(), 8 + 5 + 4 + 4 + 4);
  const auto names = LeafNames(*loop.diagram);
  for (const char* n : {"paper_closed_loop/robot_environment/arm", "paper_closed_loop/robot_environment/contact",
                        "paper_closed_loop/robot_environment/friction",
                        "paper_closed_loop/controller/observer", "paper_closed_loop/controller/friction_mrac",
                        "paper_closed_loop/controller/joint_torque_controller"})
    EXPECT_TRUE(names.count(n)) << n;
  // The loop closes through the plant's u: the controller's u drives it.
  EXPECT_TRUE(loop.controller->HasOutputPort("u"));
  EXPECT_TRUE(loop.plant->HasInputPort("u"));
}

TEST(PaperClosedLoop, FeedthroughIsPerPortSoTheLoopHasNoAlgebraicLoop) {
  ClosedLoop loop = BuildClosedLoop(ClosedLoopOptions::Defaults());
  const auto& arm = *loop.arm;
  // u acts on θ̈ only: q̈ must not read u (else u → q̈ → controller → u is a loop).
  EXPECT_FALSE(arm.get_output_port("qdd").HasDirectFeedthrough(arm.u_port()));
  EXPECT_TRUE(arm.get_output_port("qdd").HasDirectFeedthrough(arm.F_s_port()));
  // The controller's u does read q̈ directly (eq. 30), which is why the above matters.
  const auto& jtc = *loop.joint_torque;
  EXPECT_TRUE(jtc.get_output_port("u").HasDirectFeedthrough(jtc.qdd_port()));
  // The diagram evaluates: outputs at t = 0 are finite.
  auto context = loop.diagram->CreateDefaultContext();
  const Vector u = jtc.get_output_port(jtc.u_port()).Eval(context->GetSubsystemContext(jtc));
  EXPECT_TRUE(u.allFinite());
}

TEST(PaperClosedLoop, EveryAblationBuilds) {
  const VariantRegistry registry = VariantRegistry::BuiltIn();
  for (Ablation ab : AllAblations()) {
    ClosedLoopOptions o = ClosedLoopOptions::Defaults();
    o.variant = to_string(ab);
    ASSERT_TRUE(registry.Has(o.variant)) << o.variant;
    ClosedLoop loop = BuildClosedLoop(o, registry);
    ASSERT_NE(loop.diagram, nullptr) << o.variant;
    // 25 states: arm 8, rigid controller 5, tau_md filter 4, observer (or the
    // derivative filter that replaces it) 4, MRAC 4; rigid_control_only drops
    // the torque loop's filter and observer: 17. Outputs at the initial state
    // are finite.
    EXPECT_EQ(loop.diagram->num_continuous_states(), ab == Ablation::kRigidControlOnly ? 17 : 25) << o.variant;
    const bool no_observer = ab == Ablation::kNoObserver || ab == Ablation::kNoObserverSlowFilter ||
                             ab == Ablation::kRigidControlOnly || ab == Ablation::kTorqueSensorNoiseNoObserver;
    std::set<std::string> removed;
    if (no_observer) removed.insert("controller/observer");
    if (ab == Ablation::kRigidControlOnly) removed.insert("controller/joint_torque_controller");
    ExpectHandlesNullOrLive(loop, removed);
    auto context = loop.diagram->CreateDefaultContext();
    for (const LeafSystem* leaf : loop.diagram->leaves())
      for (int j = 0; j < leaf->num_output_ports(); ++j) {
        const OutputPort& port = leaf->get_output_port(OutputPortIndex(j));
        EXPECT_TRUE(port.Eval(context->GetSubsystemContext(*leaf)).allFinite()) << o.variant << ", " << port.qualified_name();
      }
  }
  EXPECT_EQ(registry.names().size(), AllAblations().size());
}

TEST(PaperClosedLoop, AblationsRewireTheSameBlocks) {
  auto build = [](Ablation ab) {
    ClosedLoopOptions o = ClosedLoopOptions::Defaults();
    o.variant = to_string(ab);
    return BuildClosedLoop(o);
  };
  const std::string c = "paper_closed_loop/controller/", p = "paper_closed_loop/robot_environment/";
  {
    ClosedLoop l = build(Ablation::kNoObserver);
    const auto n = LeafNames(*l.diagram);
    EXPECT_FALSE(n.count(c + "observer"));
    EXPECT_TRUE(n.count(c + "tau_j_filter"));
    EXPECT_EQ(l.observer, nullptr);
    // The filter, not the observer, feeds the torque loop's τ̇_j.
    const auto& f = dynamic_cast<const robot::DerivativeFilter&>(l.diagram->GetSystemByPath("controller/tau_j_filter"));
    EXPECT_EQ(f.params().omega_f, 5e4);
  }
  {
    ClosedLoop l = build(Ablation::kNoObserverSlowFilter);
    const auto& f = dynamic_cast<const robot::DerivativeFilter&>(l.diagram->GetSystemByPath("controller/tau_j_filter"));
    EXPECT_EQ(f.params().omega_f, 1000.0);
  }
  {
    ClosedLoop l = build(Ablation::kRigidControlOnly);
    const auto n = LeafNames(*l.diagram);
    EXPECT_FALSE(n.count(c + "joint_torque_controller"));
    EXPECT_FALSE(n.count(c + "observer"));
    EXPECT_EQ(l.diagram->num_continuous_states(), 8 + 5 + 4);  // arm, p̂, MRAC
    EXPECT_FALSE(l.controller->HasInputPort("tau_j_meas"));
  }
  {
    ClosedLoop l = build(Ablation::kNoAdaptation);
    EXPECT_EQ(l.rigid->params().gamma_r.norm(), 0.0);
  }
  {
    ClosedLoop l = build(Ablation::kNoFrictionComp);
    EXPECT_TRUE(LeafNames(*l.diagram).count(c + "Ft_hat_zero"));
    EXPECT_TRUE(LeafNames(*l.diagram).count(c + "friction_mrac"));  // still estimating, out of the loop
  }
  {
    ClosedLoop l = build(Ablation::kMeasuredFriction);
    EXPECT_TRUE(LeafNames(*l.diagram).count(c + "tangential_part"));
  }
  {
    ClosedLoop l = build(Ablation::kTorqueSensorNoise);
    EXPECT_EQ(l.diagram->num_discrete_states(), 2);  // the held noise sample
    EXPECT_TRUE(std::isinf(l.observer->params().c_u));
    ClosedLoop capped = build(Ablation::kTorqueSensorNoiseCapped);
    EXPECT_EQ(capped.observer->params().c_u, 10.0);
    ClosedLoop no_obs = build(Ablation::kTorqueSensorNoiseNoObserver);
    EXPECT_EQ(no_obs.observer, nullptr);
    EXPECT_EQ(no_obs.diagram->num_discrete_states(), 2);
  }
  EXPECT_EQ(build(Ablation::kNominal).diagram->num_discrete_states(), 0);
  (void)p;
}

// A seventh ablation is a few lines (the examples of docs/results.md).
TEST(PaperClosedLoop, ASeventhAblationIsAFewLines) {
  VariantRegistry registry = VariantRegistry::BuiltIn();
  // A parameter change...
  registry.Register({"exact_friction_sign", "plant and MRAC with the exact sgn(ν)",
                     [](ClosedLoopOptions& o) { o.SetFrictionSign(robot::SignMode::kExact); }, {}});
  // ...and a rewiring: the torque loop without the Â τ̈_md feedforward.
  registry.Register({"no_tau_md_ddot", "joint torque controller with τ̈_md := 0", {},
                     [](ClosedLoopAssembly& a) {
                       a.controller.Disconnect("tau_md_filter.ydd", "joint_torque_controller.tau_md_ddot");
                       a.controller.AddSystem<Constant>(Vector::Zero(2), "zero");
                       a.controller.Connect("zero.y", "joint_torque_controller.tau_md_ddot");
                     }});
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = "exact_friction_sign";
  ClosedLoop loop = BuildClosedLoop(o, registry);
  EXPECT_EQ(loop.friction->params().sign_mode, robot::SignMode::kExact);
  EXPECT_EQ(loop.mrac->params().sign_mode, robot::SignMode::kExact);
  o.variant = "no_tau_md_ddot";
  ClosedLoop rewired = BuildClosedLoop(o, registry);
  EXPECT_NO_THROW(rewired.diagram->GetSystemByPath("controller/zero"));

  // A wrong edit is reported by Build, not built: removing the rigid
  // controller leaves the torque loop's tau_md input unconnected.
  registry.Register({"broken", "", {}, [](ClosedLoopAssembly& a) { a.controller.RemoveSystem(*a.rigid()); }});
  o.variant = "broken";
  EXPECT_THROW(BuildClosedLoop(o, registry), Error);
}

TEST(PaperClosedLoop, AVariantThatRemovesBlocksLeavesNoDanglingHandle) {
  VariantRegistry registry = VariantRegistry::BuiltIn();
  int rewired = 0;
  registry.Register({"bare_rigid_loop", "u := τ_md, F̂_t := 0: no MRAC, observer or joint torque loop", {},
                     [&rewired](ClosedLoopAssembly& a) {
                       DiagramBuilder& b = a.controller;
                       ASSERT_NE(a.mrac(), nullptr);
                       b.RemoveSystem("friction_mrac");
                       b.RemoveSystem(*a.observer());
                       b.RemoveSystem("joint_torque_controller");
                       // The assembly cannot hand out what is gone.
                       EXPECT_EQ(a.mrac(), nullptr);
                       EXPECT_EQ(a.observer(), nullptr);
                       EXPECT_EQ(a.joint_torque(), nullptr);
                       b.AddSystem<Constant>(Vector::Zero(2), "Ft_hat_zero");
                       b.Connect("Ft_hat_zero.y", "rigid_controller.Ft_hat");
                       b.ExportOutput(b.GetOutputPortByName("rigid_controller.tau_md"), "u");
                       ++rewired;
                     }});
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = "bare_rigid_loop";
  const ClosedLoop loop = BuildClosedLoop(o, registry);
  EXPECT_EQ(rewired, 1);
  ExpectHandlesNullOrLive(loop, {"controller/joint_torque_controller", "controller/observer",
                                 "controller/friction_mrac"});
  // arm 8, rigid controller 5, τ_md filter 4 (still there, read by nobody).
  EXPECT_EQ(loop.diagram->num_continuous_states(), 17);
  // No observer, so no tolerance entry for it (the Simulator would reject the path).
  EXPECT_TRUE(loop.options.simulator.atol_by_system.empty());
  Simulator sim(*loop.diagram, loop.options.simulator);
  const SimulationResult r = sim.AdvanceTo(0.05);
  EXPECT_FALSE(r.stopped_early) << r.stop_reason;
  EXPECT_EQ(sim.get_context().time(), 0.05);
  EXPECT_TRUE(sim.get_context().continuous_state().allFinite());
  EXPECT_GT(loop.logger->GetLog(sim.get_context()).num_samples(), 40);
}

TEST(PaperClosedLoop, ABlockReplacedByAnotherTypeUnderItsNameHasANullHandle) {
  VariantRegistry registry;
  registry.Register({"filter_named_observer", "no_observer, with the filter called observer", {},
                     [](ClosedLoopAssembly& a) {
                       DiagramBuilder& b = a.controller;
                       b.RemoveSystem("observer");
                       auto* f = b.AddSystem<robot::DerivativeFilter>(a.options.tau_j_filter, "observer");
                       EXPECT_EQ(a.observer(), nullptr);  // a DerivativeFilter, not a SlidingObserver
                       EXPECT_EQ(b.GetConnectedSource("joint_torque_controller.tau_j_dot"), nullptr);
                       b.ExportInput(f->get_input_port("u"), "tau_j_meas");
                       b.Connect(f->get_output_port("yd"), a.joint_torque()->get_input_port("tau_j_dot"));
                       b.ExportOutput(f->get_output_port("y"), "x1_hat");
                       b.ExportOutput(f->get_output_port("yd"), "x2_hat");
                     }});
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = "filter_named_observer";
  const ClosedLoop loop = BuildClosedLoop(o, registry);
  ExpectHandlesNullOrLive(loop, {"controller/observer"});
  EXPECT_NE(dynamic_cast<const robot::DerivativeFilter*>(&loop.diagram->GetSystemByPath("controller/observer")),
            nullptr);
  // observer_atol is the sliding observer's: the filter keeps simulator.atol.
  EXPECT_TRUE(loop.options.simulator.atol_by_system.empty());
  EXPECT_EQ(Simulator(*loop.diagram, loop.options.simulator).absolute_tolerances().maxCoeff(), 1e-9);
}

TEST(PaperClosedLoop, UnknownVariantAndInconsistentOptionsThrow) {
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = "no_such_thing";
  try {
    BuildClosedLoop(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rigid_control_only"), std::string::npos) << e.what();
  }
  ClosedLoopOptions s = ClosedLoopOptions::Defaults();
  s.friction.sign_mode = robot::SignMode::kExact;  // the MRAC still uses tanh
  EXPECT_THROW(BuildClosedLoop(s), Error);
  ClosedLoopOptions k = ClosedLoopOptions::Defaults();
  k.contact.K_s = 200.0;
  EXPECT_THROW(BuildClosedLoop(k), Error);
}

TEST(PaperClosedLoop, ObserverAtolBecomesTheToleranceOfTheObserverByPath) {
  const ClosedLoop loop = BuildClosedLoop(ClosedLoopOptions::Defaults());
  const Diagram& d = *loop.diagram;
  const SimulatorConfig& sim = loop.options.simulator;
  EXPECT_EQ(sim.atol_per_state.size(), 0);
  ASSERT_EQ(sim.atol_by_system.size(), 1u);
  EXPECT_EQ(sim.atol_by_system[0].first, "controller/observer");
  EXPECT_EQ(sim.atol_by_system[0].second, 1e-6);
  // Resolved by the simulator: the observer's four states 1e-6, the rest atol.
  const Simulator simulator(d, sim);
  const Vector& atol = simulator.absolute_tolerances();
  ASSERT_EQ(atol.size(), d.num_continuous_states());
  const int begin = d.continuous_state_offset(*loop.observer);
  for (int i = 0; i < d.num_continuous_states(); ++i) {
    const bool observer = i >= begin && i < begin + 4;
    EXPECT_EQ(atol(i), observer ? 1e-6 : 1e-9) << "state " << i;
  }
  // 0 means one tolerance for every state; a tolerance vector the user set is kept alone.
  ClosedLoopOptions uniform = ClosedLoopOptions::Defaults();
  uniform.observer_atol = 0.0;
  EXPECT_TRUE(BuildClosedLoop(uniform).options.simulator.atol_by_system.empty());
  ClosedLoopOptions own = ClosedLoopOptions::Defaults();
  own.simulator.atol_per_state = Vector::Constant(d.num_continuous_states(), 3e-9);
  const ClosedLoop own_loop = BuildClosedLoop(own);
  EXPECT_EQ(own_loop.options.simulator.atol_per_state, own.simulator.atol_per_state);
  EXPECT_TRUE(own_loop.options.simulator.atol_by_system.empty());
  // The caller's own entries come after the observer's, so they win.
  ClosedLoopOptions by_path = ClosedLoopOptions::Defaults();
  by_path.simulator.atol_by_system = {{"controller", 2e-8}};
  const ClosedLoop by_path_loop = BuildClosedLoop(by_path);
  const auto& entries = by_path_loop.options.simulator.atol_by_system;
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0], (std::pair<std::string, double>("controller/observer", 1e-6)));
  EXPECT_EQ(entries[1], (std::pair<std::string, double>("controller", 2e-8)));
  EXPECT_EQ(Simulator(*by_path_loop.diagram, by_path_loop.options.simulator).absolute_tolerances()(begin), 2e-8);
  // Without the observer there is no entry (a path to nothing would throw in the Simulator).
  ClosedLoopOptions no_obs = ClosedLoopOptions::Defaults();
  no_obs.variant = "no_observer";
  const ClosedLoop no_obs_loop = BuildClosedLoop(no_obs);
  EXPECT_TRUE(no_obs_loop.options.simulator.atol_by_system.empty());
  EXPECT_NO_THROW(Simulator(*no_obs_loop.diagram, no_obs_loop.options.simulator));
  ClosedLoopOptions bad = ClosedLoopOptions::Defaults();
  bad.observer_atol = -1.0;
  try {
    BuildClosedLoop(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("observer_atol must be a finite number >= 0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace blockwork::diagrams
