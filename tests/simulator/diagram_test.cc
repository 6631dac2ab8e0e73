// Simulating diagrams: nested equals flat, determinism, statistics that
// match what the blocks saw.
#include "simulator/test_systems.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::simtest {
namespace {

// Oscillator -> gain -> driven lag -> unit gain -> recorder.
struct Loop {
  std::unique_ptr<Diagram> diagram;
  const Recorder* recorder{nullptr};
};

std::unique_ptr<LeafSystem> MakeOsc() {
  Matrix a(2, 2);
  a << 0, 1, -4, -0.1;
  return std::make_unique<LinearOde>("osc", a, Vector::Unit(2, 0));
}
std::unique_ptr<LeafSystem> MakeLag() {
  return std::make_unique<LinearOde>("lag", Matrix::Constant(2, 2, 0.0) - 3 * Matrix::Identity(2, 2),
                                     Vector::Zero(2), /*has_input=*/true);
}

Loop FlatLoop() {
  DiagramBuilder b("flat");
  auto* osc = b.AddSystem(MakeOsc());
  auto* gain = b.AddSystem<TestGain>("gain", 2, 1.5);
  auto* lag = b.AddSystem(MakeLag());
  auto* rec = b.AddSystem<Recorder>("rec", 2, 0.05);
  auto* pick = b.AddSystem<TestGain>("pick", 2, 1.0);
  b.Connect(osc->get_output_port(), gain->get_input_port());
  b.Connect(gain->get_output_port(), lag->get_input_port());
  b.Connect(lag->get_output_port(), pick->get_input_port());
  b.Connect(pick->get_output_port(), rec->get_input_port());
  Loop out;
  out.recorder = rec;
  out.diagram = b.Build();
  return out;
}

Loop NestedLoop() {
  // The same leaves in the same order, with osc + gain inside a sub-diagram.
  DiagramBuilder inner("source");
  auto* osc = inner.AddSystem(MakeOsc());
  auto* gain = inner.AddSystem<TestGain>("gain", 2, 1.5);
  inner.Connect(osc->get_output_port(), gain->get_input_port());
  inner.ExportOutput(gain->get_output_port(), "y");
  DiagramBuilder b("nested");
  auto* src = b.AddSystem(inner.Build());
  auto* lag = b.AddSystem(MakeLag());
  auto* rec = b.AddSystem<Recorder>("rec", 2, 0.05);
  auto* pick = b.AddSystem<TestGain>("pick", 2, 1.0);
  b.Connect(src->get_output_port("y"), lag->get_input_port());
  b.Connect(lag->get_output_port(), pick->get_input_port());
  b.Connect(pick->get_output_port(), rec->get_input_port());
  Loop out;
  out.recorder = rec;
  out.diagram = b.Build();
  return out;
}

TEST(SimulatorDiagrams, NestedDiagramGivesTheFlatTrajectory) {
  for (IntegratorKind kind : kAllIntegrators) {
    Loop flat = FlatLoop();
    Loop nested = NestedLoop();
    ASSERT_EQ(flat.diagram->num_continuous_states(), nested.diagram->num_continuous_states());
    SimulatorConfig config;
    config.integrator = kind;
    Simulator a(*flat.diagram, config), b(*nested.diagram, config);
    a.AdvanceTo(3.0);
    b.AdvanceTo(3.0);
    ASSERT_EQ(flat.recorder->times().size(), 61u);
    ASSERT_EQ(nested.recorder->times().size(), flat.recorder->times().size());
    for (std::size_t k = 0; k < flat.recorder->times().size(); ++k) {
      EXPECT_EQ(nested.recorder->times()[k], flat.recorder->times()[k]);
      EXPECT_NEAR((nested.recorder->values()[k] - flat.recorder->values()[k]).cwiseAbs().maxCoeff(), 0.0,
                  1e-12)
          << to_string(kind) << " sample " << k;
    }
    EXPECT_EQ(a.stats().steps, b.stats().steps);
  }
}

TEST(SimulatorDiagrams, TwoRunsAreBitIdentical) {
  std::vector<std::vector<double>> runs;
  for (int run = 0; run < 2; ++run) {
    DiagramBuilder builder("det");
    auto* ode = builder.AddSystem(MakeOsc());
    auto* sampler = builder.AddSystem<TestSampler>("sampler", 0.07);
    auto* ball = builder.AddSystem<BouncingBall>(1.0, 9.81, 0.7);
    auto* rec = builder.AddSystem<Recorder>("rec", 2, 0.0);
    builder.Connect(ode->get_output_port(), rec->get_input_port());
    auto* pick = builder.AddSystem<TestGain>("pick", 2, 1.0);
    builder.Connect(ode->get_output_port(), pick->get_input_port());
    auto* pick1 = builder.AddSystem<TimeSource>("zero", [](double) { return 0.0; });
    builder.Connect(pick1->get_output_port(), sampler->get_input_port());
    (void)ball;
    auto diagram = builder.Build();
    Simulator sim(*diagram);
    sim.AdvanceTo(2.0);
    std::vector<double> trace;
    for (std::size_t k = 0; k < rec->times().size(); ++k) {
      trace.push_back(rec->times()[k]);
      trace.push_back(rec->values()[k][0]);
      trace.push_back(rec->values()[k][1]);
    }
    const auto all = sim.get_context().continuous_state();
    trace.insert(trace.end(), all.data(), all.data() + all.size());
    runs.push_back(trace);
  }
  ASSERT_GT(runs[0].size(), 30u);
  EXPECT_EQ(runs[0], runs[1]);  // bit for bit
}

TEST(SimulatorDiagrams, RhsEvaluationCountMatchesTheBlockAcrossRestarts) {
  for (IntegratorKind kind : kAllIntegrators) {
    DiagramBuilder builder("count");
    Matrix a(2, 2);
    a << 0, 1, -4, -0.5;
    auto* ode = builder.AddSystem<LinearOde>("osc", a, Vector::Unit(2, 0));
    auto* sampler = builder.AddSystem<TestSampler>("sampler", 0.1);
    auto* pick = builder.AddSystem<TimeSource>("zero", [](double) { return 0.0; });
    builder.Connect(pick->get_output_port(), sampler->get_input_port());
    auto diagram = builder.Build();
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(*diagram, config);
    sim.AdvanceTo(1.0);
    const SimulatorStats& s = sim.stats();
    // Every evaluation the integrators made (including difference-quotient
    // Jacobian columns) is counted, summed over the 9 restarts.
    EXPECT_EQ(s.rhs_evals, ode->derivative_calls()) << to_string(kind);
    EXPECT_EQ(s.reinitializations, 9) << to_string(kind);
    EXPECT_EQ(s.discrete_updates, 11) << to_string(kind);
    EXPECT_GE(s.steps, 10) << to_string(kind);
    if (kind == IntegratorKind::kCvodeBdf || kind == IntegratorKind::kArkodeEsdirk) {
      EXPECT_GE(s.jacobian_evals, 10) << to_string(kind);  // at least one per restart
      EXPECT_GE(s.nonlinear_iterations, s.steps) << to_string(kind);
    }
    EXPECT_THAT(to_string(s), testing::HasSubstr("reinitializations=9"));
    EXPECT_THAT(to_string(s), testing::HasSubstr("rhs_evals=" + std::to_string(s.rhs_evals) + " "));
    if (kind == IntegratorKind::kCvodeAdams) {
      EXPECT_GE(s.nonlinear_iterations, s.steps);
    }
  }
}

}  // namespace
}  // namespace blockwork::simtest
