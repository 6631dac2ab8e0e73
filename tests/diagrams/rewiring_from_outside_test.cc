// Ablations of the paper loop written as user code: each is registered in a
// local VariantRegistry (the library is not edited) and edits the builders
// BuildClosedLoop hands out, finding what to change in their listings.
//   1. the joint torque controller reads x̂₁ instead of the measured τ_j;
//   2. a ±40 N m saturation on τ_md, between the rigid controller and its readers;
//   3. the MRAC replaced by a constant F̂_t = 0;
//   and a top-level edit (rewire_top) between the controller and the plant.
#include "support/error_of.h"
#include "support/port_names.h"
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/saturation.h>
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/framework/simulator.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace blockwork::diagrams {
namespace {

using ::testing::HasSubstr;
using test::Names;
bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
std::vector<std::string> TargetsOf(const std::vector<Diagram::ExportedInput>& inputs, const std::string& name) {
  for (const auto& e : inputs)
    if (e.name == name) return Names(e.targets);
  return {};
}

ClosedLoopOptions Options(const std::string& variant) {
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = variant;
  return o;
}

RunResult RunFor(const std::string& variant, double t_final, const VariantRegistry& registry) {
  RunOptions run;
  run.t_final = t_final;
  return RunClosedLoop(Options(variant), run, registry);
}

// The last row's value of `column`.
double Final(const Trace& trace, const std::string& column) { return trace.rows.back()[trace.column(column)]; }

// ---- 1. τ_j from the observer ----------------------------------------------------

TEST(RewiringFromOutside, JointTorqueControllerReadsTheObserverEstimate) {
  struct Seen {
    std::optional<std::string> exported_before, exported_after;
    const OutputPort* source{nullptr};
    const OutputPort* x1_hat{nullptr};
    std::vector<std::string> connections, tau_j_meas_targets;
  } seen;
  VariantRegistry registry;
  registry.Register({"tau_j_from_observer", "the torque loop reads x̂₁ instead of τ_j,meas", {},
                     [&seen](ClosedLoopAssembly& a) {
                       DiagramBuilder& b = a.controller;
                       const InputPort& tau_j = b.GetInputPortByName("joint_torque_controller.tau_j");
                       seen.exported_before = b.GetExportedInputName(tau_j);
                       b.DisconnectExportedInput("tau_j_meas", tau_j);
                       b.Connect("observer.x1_hat", "joint_torque_controller.tau_j");
                       seen.exported_after = b.GetExportedInputName(tau_j);
                       seen.source = b.GetConnectedSource(tau_j);
                       seen.x1_hat = &b.GetOutputPortByName("observer.x1_hat");
                       seen.connections = Names(b.GetConnections("joint_torque_controller"));
                       seen.tau_j_meas_targets = TargetsOf(b.exported_inputs(), "tau_j_meas");
                     }});
  const ClosedLoop loop = BuildClosedLoop(Options("tau_j_from_observer"), registry);
  // The builder's listings, as the variant saw them.
  EXPECT_EQ(seen.exported_before, std::optional<std::string>("tau_j_meas"));
  EXPECT_EQ(seen.exported_after, std::nullopt);
  ASSERT_NE(seen.source, nullptr);
  EXPECT_EQ(seen.source, seen.x1_hat);
  EXPECT_TRUE(Contains(seen.connections, "observer.x1_hat -> joint_torque_controller.tau_j"));
  EXPECT_EQ(seen.tau_j_meas_targets, std::vector<std::string>{"observer.tau_j"});  // the observer still measures
  // The built controller has the same structure.
  EXPECT_TRUE(Contains(Names(loop.controller->connections()), "observer.x1_hat -> joint_torque_controller.tau_j"));
  EXPECT_EQ(TargetsOf(loop.controller->exported_inputs(), "tau_j_meas"), std::vector<std::string>{"observer.tau_j"});

  // A short run: the torque loop sees x̂₁, not the measurement, and still tracks.
  Simulator sim(*loop.diagram, loop.options.simulator);
  ASSERT_FALSE(sim.AdvanceTo(0.2).stopped_early);
  const Context& root = sim.get_context();
  const auto& jtc = *loop.joint_torque;
  const Vector seen_tau_j = jtc.get_input_port("tau_j").Eval(root.GetSubsystemContext(jtc));
  const Vector x1_hat = loop.observer->get_output_port("x1_hat").Eval(root.GetSubsystemContext(*loop.observer));
  const auto& sensor = loop.diagram->GetSystemByPath("robot_environment/torque_sensor");
  const Vector measured = sensor.get_output_port("y").Eval(root.GetSubsystemContext(sensor));
  EXPECT_EQ(seen_tau_j, x1_hat);
  EXPECT_NE(seen_tau_j, measured);
  std::printf("[ rewiring ] tau_j_from_observer at 0.2 s: x1_hat - tau_j_meas = %.3g, %.3g N m\n",
              x1_hat[0] - measured[0], x1_hat[1] - measured[1]);
  EXPECT_LT((x1_hat - measured).cwiseAbs().maxCoeff(), 1e-5);  // the observer tracks the measurement (2e-7 here)

  const RunResult r = RunFor("tau_j_from_observer", 0.2, registry);
  const RunResult nominal = RunFor("nominal", 0.2, VariantRegistry::BuiltIn());
  ASSERT_TRUE(r.completed) << r.status;
  const double dx = Final(r.trace, "x") - Final(nominal.trace, "x");
  std::printf("[ rewiring ] tau_j_from_observer at 0.2 s: x - x_nominal = %.3g m\n", dx);
  EXPECT_NE(dx, 0.0);             // a different loop...
  EXPECT_LT(std::abs(dx), 1e-8);  // ...that tracks like the nominal one (1.4e-11 m here)
}

// ---- 2. τ_md saturated at ±40 N m ------------------------------------------------------

// The bound: the nominal |τ_md,1| is 45.6 N m at t = 0 and peaks at 86.6 N m
// within 0.5 s, so a ±40 N m saturation is active from the start.
constexpr double kTauMdLimit = 40.0;

TEST(RewiringFromOutside, SaturationInsertedOnTauMdBoundsWhatTheTorqueLoopSees) {
  std::vector<std::string> readers;
  VariantRegistry registry;
  registry.Register(
      {"saturated_tau_md", "τ_md clamped to ±40 N m before the filter and the torque loop", {},
       [&readers](ClosedLoopAssembly& a) {
         DiagramBuilder& b = a.controller;
         auto* sat = b.AddSystem<Saturation>(-kTauMdLimit, kTauMdLimit, 2, "tau_md_saturation");
         const OutputPort& tau_md = b.GetOutputPortByName("rigid_controller.tau_md");
         for (const InputPort* reader : b.GetConnectedTargets(tau_md)) {  // a copy: the edits below change it
           readers.push_back(reader->qualified_name());
           b.Disconnect(tau_md, *reader);
           b.Connect(sat->get_output_port("y"), *reader);
         }
         b.Connect(tau_md, sat->get_input_port("u"));
         // The trace's tau_md columns show what the torque loop gets.
         b.RepointExportedOutput("tau_md", sat->get_output_port("y"));
       }});
  const ClosedLoop loop = BuildClosedLoop(Options("saturated_tau_md"), registry);
  EXPECT_EQ(readers, (std::vector<std::string>{"tau_md_filter.u", "joint_torque_controller.tau_md"}));
  const auto& names = Names(loop.controller->connections());
  EXPECT_TRUE(Contains(names, "rigid_controller.tau_md -> tau_md_saturation.u"));
  EXPECT_TRUE(Contains(names, "tau_md_saturation.y -> tau_md_filter.u"));
  EXPECT_TRUE(Contains(names, "tau_md_saturation.y -> joint_torque_controller.tau_md"));
  EXPECT_FALSE(Contains(names, "rigid_controller.tau_md -> joint_torque_controller.tau_md"));

  // 0.5 s with the nominal options; after every step, the value the torque
  // loop reads and the rigid controller's own τ_md.
  const auto& jtc = *loop.joint_torque;
  const auto& rigid = *loop.rigid;
  double max_seen = 0.0, max_raw = 0.0;
  long steps = 0;
  Simulator sim(*loop.diagram, loop.options.simulator);
  sim.set_monitor([&](const Context& root) {
    const Vector seen = jtc.get_input_port("tau_md").Eval(root.GetSubsystemContext(jtc));
    const Vector raw = rigid.get_output_port("tau_md").Eval(root.GetSubsystemContext(rigid));
    max_seen = std::max(max_seen, seen.cwiseAbs().maxCoeff());
    max_raw = std::max(max_raw, raw.cwiseAbs().maxCoeff());
    ++steps;
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(0.5);
  ASSERT_FALSE(r.stopped_early) << r.stop_reason;
  std::printf("[ rewiring ] saturated_tau_md, 0.5 s, %ld steps: max |tau_md| seen %.6g, unsaturated %.6g N m\n",
              steps, max_seen, max_raw);
  EXPECT_GT(steps, 100);
  EXPECT_GT(max_raw, kTauMdLimit);      // the saturation has something to do...
  EXPECT_EQ(max_seen, kTauMdLimit);     // ...and the torque loop never sees more (it does reach the limit)

  // The trace (its tau_md re-pointed to the saturation) agrees.
  const RunResult run = RunFor("saturated_tau_md", 0.5, registry);
  ASSERT_TRUE(run.completed) << run.status;
  double trace_max = 0.0;
  for (const auto& row : run.trace.rows)
    trace_max = std::max({trace_max, std::abs(row[run.trace.column("tau_md1")]),
                          std::abs(row[run.trace.column("tau_md2")])});
  EXPECT_EQ(trace_max, kTauMdLimit);
  const Metrics m = ComputeMetrics(run.trace);
  std::printf("[ rewiring ] saturated_tau_md, 0.5 s: max |x - x_d| %.3g m, max |f_n - F_d| %.3g N\n",
              m.x_err.max_all, m.force_err.max_all);
}

// ---- 3. the MRAC replaced by F̂_t = 0 ----------------------------------------------

TEST(RewiringFromOutside, MracReplacedByAConstantFrictionEstimate) {
  std::vector<std::string> inputs_after;
  VariantRegistry registry = VariantRegistry::BuiltIn();
  registry.Register({"constant_Ft_hat", "F̂_t := [0, 0] from a Constant in the MRAC's place", {},
                     [&inputs_after](ClosedLoopAssembly& a) {
                       DiagramBuilder& b = a.controller;
                       b.RemoveSystem("friction_mrac");  // with its exports xd, xdd, F_s, mu_hat, Ft_hat
                       for (const auto& e : b.exported_inputs()) inputs_after.push_back(e.name);
                       // Under the MRAC's name, so the handle's type check is what makes it null.
                       b.AddSystem<Constant>(Vector::Zero(2), "friction_mrac");
                       b.Connect("friction_mrac.y", "rigid_controller.Ft_hat");
                       b.ExportOutput(b.GetOutputPortByName("friction_mrac.y"), "Ft_hat");
                     }});
  const ClosedLoop loop = BuildClosedLoop(Options("constant_Ft_hat"), registry);
  EXPECT_EQ(inputs_after, (std::vector<std::string>{"q", "qd", "F_n", "qdd", "tau_j_meas"}));
  EXPECT_EQ(loop.mrac, nullptr);
  const System& replacement = loop.diagram->GetSystemByPath("controller/friction_mrac");
  EXPECT_NE(dynamic_cast<const Constant*>(&replacement), nullptr);
  EXPECT_FALSE(loop.controller->HasInputPort("xd"));
  EXPECT_FALSE(loop.controller->HasOutputPort("mu_hat"));
  EXPECT_EQ(loop.diagram->num_continuous_states(), 25 - 4);  // the MRAC's four states are gone

  const RunResult r = RunFor("constant_Ft_hat", 0.2, registry);
  ASSERT_TRUE(r.completed) << r.status;
  EXPECT_EQ(r.t_reached, 0.2);
  EXPECT_TRUE(std::isnan(Final(r.trace, "mu_hat")));  // no estimator, no estimate
  // The same loop as no_friction_comp (F̂_t := 0 with the MRAC still
  // estimating out of the loop), up to the integration error.
  const RunResult nfc = RunFor("no_friction_comp", 0.2, registry);
  ASSERT_TRUE(nfc.completed);
  const double dx = std::abs(Final(r.trace, "x") - Final(nfc.trace, "x"));
  const double dfn = std::abs(Final(r.trace, "f_n") - Final(nfc.trace, "f_n"));
  std::printf("[ rewiring ] constant_Ft_hat vs no_friction_comp at 0.2 s: |dx| = %.3g m, |df_n| = %.3g N\n", dx, dfn);
  EXPECT_LT(dx, 1e-8);   // 1.8e-11 m here
  EXPECT_LT(dfn, 1e-7);  // 1.1e-10 N here

  // A lookup by path of a block that is gone throws, naming what is there.
  registry.Register({"no_mrac_block", "", {}, [](ClosedLoopAssembly& a) {
                       a.controller.RemoveSystem("friction_mrac");
                       a.controller.AddSystem<Constant>(Vector::Zero(2), "Ft_hat_zero");
                       a.controller.Connect("Ft_hat_zero.y", "rigid_controller.Ft_hat");
                     }});
  const ClosedLoop gone = BuildClosedLoop(Options("no_mrac_block"), registry);
  EXPECT_EQ(gone.mrac, nullptr);
  EXPECT_THAT(test::ErrorOf([&] { gone.diagram->GetSystemByPath("controller/friction_mrac"); }),
              HasSubstr("diagram 'controller' has no subsystem 'friction_mrac'"));
}

// ---- the top-level builder ------------------------------------------------------------

TEST(RewiringFromOutside, TopLevelHookSeesTheWiredSubDiagrams) {
  std::vector<std::string> controller_connections;
  VariantRegistry registry;
  // A unit gain between the controller's u and the plant's u: a different
  // diagram computing the same numbers.
  registry.Register({"unit_actuator", "u through a unit gain at the top level", {}, {}, false,
                     [&controller_connections](TopLevelAssembly& t) {
                       ASSERT_NE(t.plant(), nullptr);
                       ASSERT_NE(t.controller(), nullptr);
                       controller_connections = Names(t.top.GetConnections("controller"));
                       t.top.Disconnect("controller.u", "robot_environment.u");
                       t.top.AddSystem<Gain>(1.0, 2, "actuator");
                       t.top.Connect("controller.u", "actuator.u");
                       t.top.Connect("actuator.y", "robot_environment.u");
                     }});
  const ClosedLoop loop = BuildClosedLoop(Options("unit_actuator"), registry);
  // Every measurement comes from the plant output of the same name, and u goes back.
  EXPECT_EQ(controller_connections.size(), 8u + 1u);
  for (const char* m : {"q", "qd", "F_n", "qdd", "tau_j_meas", "xd", "xdd", "F_s"})
    EXPECT_TRUE(Contains(controller_connections, std::string("robot_environment.") + m + " -> controller." + m)) << m;
  EXPECT_TRUE(Contains(controller_connections, "controller.u -> robot_environment.u"));
  EXPECT_TRUE(Contains(Names(loop.diagram->connections()), "actuator.y -> robot_environment.u"));
  EXPECT_NE(loop.logger, nullptr);

  const RunResult r = RunFor("unit_actuator", 0.1, registry);
  const RunResult nominal = RunFor("nominal", 0.1, VariantRegistry::BuiltIn());
  ASSERT_TRUE(r.completed) << r.status;
  ASSERT_EQ(r.trace.rows.size(), nominal.trace.rows.size());
  for (size_t k = 0; k < r.trace.rows.size(); ++k)
    for (size_t i = 0; i < r.trace.columns.size(); ++i) {
      const double a = r.trace.rows[k][i], b = nominal.trace.rows[k][i];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b)))
          << r.trace.columns[i] << " at row " << k << ": " << a << " vs " << b;
    }
  EXPECT_EQ(r.stats.steps, nominal.stats.steps);

  // Removing a sub-diagram: the hook's accessors say so, and Build names what is left unconnected.
  bool saw_null = false;
  registry.Register({"no_controller", "", {}, {}, false, [&saw_null](TopLevelAssembly& t) {
                       t.top.RemoveSystem("controller");
                       saw_null = t.controller() == nullptr && t.plant() != nullptr;
                     }});
  EXPECT_THAT(test::ErrorOf([&] { BuildClosedLoop(Options("no_controller"), registry); }),
              HasSubstr("Build: diagram 'paper_closed_loop' has 1 unconnected input port(s): 'robot_environment.u'"));
  EXPECT_TRUE(saw_null);
}

}  // namespace
}  // namespace blockwork::diagrams
