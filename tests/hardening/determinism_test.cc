// Determinism of simulation: the same hybrid diagram (continuous state,
// periodic discrete updates, seeded noise, a zero-crossing with a state
// reset, an initialization event) and the same settings give bit-identical
// logs, final states and statistics: across two simulators on one diagram,
// across two Build calls (with the heap laid out differently), and after
// re-initializing one simulator from the same initial context, and on a
// cloned context.
#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gaussian_noise_source.h>
#include <blockwork/blocks/mux.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

namespace blockwork {
namespace {

/// A ball: ḣ = v, v̇ = −g + 0.5 u_0; at h = 0 falling, v ← −e v.
class PushedBall : public LeafSystem {
 public:
  PushedBall() : LeafSystem("ball") {
    u_ = DeclareInputPort("push", 2);  // reads entry 0 only
    DeclareVectorOutputPort("hv", 2, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y = c.continuous_state(); });
    DeclareContinuousState(Vector::Constant(2, 0.0));
    DeclareInitializationEvent([](Context& c) {  // start at rest, 1 m up
      c.get_mutable_continuous_state() << 1.0, 0.0;
    });
    DeclareWitnessFunction(
        "floor", CrossingDirection::kFalling, [](const Context& c) { return c.continuous_state()(0); },
        [](Context& c) {
          auto x = c.get_mutable_continuous_state();
          x(0) = 0.0;
          x(1) = -0.85 * x(1);
        });
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot(0) = c.continuous_state()(1);
    xdot(1) = -9.81 + 0.5 * c.input(u_)(0);
  }
  InputPortIndex u_;
};

struct Hybrid {
  std::unique_ptr<Diagram> diagram;
  const SignalLogger* logger{nullptr};
};

// ball.hv -> zoh (0.05 s) --+--> adder -> lag (tau 0.2) -> ball.push
//                   noise --+   (seeded, 0.03 s)
// logger (per step) records [h, v, lag].
Hybrid MakeHybrid(const std::string& outer_name) {
  DiagramBuilder inner("sampling");
  auto* zoh = inner.AddSystem<ZeroOrderHold>(2, 0.05, 0.0, "zoh");
  auto* noise = inner.AddSystem<GaussianNoiseSource>(0.1, 2, 0.03, 42u, "noise");
  auto* adder = inner.AddSystem<Adder>("++", 2, "sum");
  inner.Connect(zoh->get_output_port(), adder->get_input_port(adder->u(0)));
  inner.Connect(noise->get_output_port(), adder->get_input_port(adder->u(1)));
  inner.ExportInput(zoh->get_input_port(), "hv");
  inner.ExportOutput(adder->get_output_port(), "sampled");

  DiagramBuilder b(outer_name);
  auto* ball = b.AddSystem<PushedBall>();
  auto* sampling = b.AddSystem(inner.Build());
  auto* lag = b.AddSystem<FirstOrderLag>(0.2, 2, "lag", FirstOrderLagOptions{Vector(), true});
  auto* mux = b.AddSystem<Mux>(std::vector<int>{2, 2}, "mux");
  Hybrid h;
  auto* logger = b.AddSystem<SignalLogger>(4, "log");
  h.logger = logger;
  b.Connect(ball->get_output_port(), sampling->get_input_port("hv"));
  b.Connect(sampling->get_output_port("sampled"), lag->get_input_port());
  b.Connect("lag.y", "ball.push");
  b.Connect(ball->get_output_port(), mux->get_input_port(InputPortIndex(0)));
  b.Connect(lag->get_output_port(), mux->get_input_port(InputPortIndex(1)));
  b.Connect(mux->get_output_port(), logger->get_input_port());
  h.diagram = b.Build();
  return h;
}

struct SimRun {
  std::vector<double> times;
  std::vector<double> values;
  std::vector<double> final_state;
  std::vector<double> final_discrete;
  SimulatorStats stats;
};

SimRun Simulate(const Hybrid& h, Simulator& sim, double t_final) {
  sim.AdvanceTo(t_final);
  SimRun r;
  const SignalLog& log = h.logger->GetLog(sim.get_context());
  r.times = log.times();
  for (int k = 0; k < log.num_samples(); ++k)
    for (int i = 0; i < log.size(); ++i) r.values.push_back(log.value(k)(i));
  const auto xc = sim.get_context().continuous_state();
  r.final_state.assign(xc.data(), xc.data() + xc.size());
  const auto xd = sim.get_context().discrete_state();
  r.final_discrete.assign(xd.data(), xd.data() + xd.size());
  r.stats = sim.stats();
  return r;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void ExpectIdentical(const SimRun& a, const SimRun& b, const std::string& what) {
  EXPECT_TRUE(SameBits(a.times, b.times)) << what << ": log times differ";
  EXPECT_TRUE(SameBits(a.values, b.values)) << what << ": logged values differ";
  EXPECT_TRUE(SameBits(a.final_state, b.final_state)) << what << ": final continuous state differs";
  EXPECT_TRUE(SameBits(a.final_discrete, b.final_discrete)) << what << ": final discrete state differs";
  EXPECT_EQ(a.stats.steps, b.stats.steps) << what;
  EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals) << what;
  EXPECT_EQ(a.stats.jacobian_evals, b.stats.jacobian_evals) << what;
  EXPECT_EQ(a.stats.discrete_updates, b.stats.discrete_updates) << what;
  EXPECT_EQ(a.stats.witness_events, b.stats.witness_events) << what;
  EXPECT_EQ(a.stats.reinitializations, b.stats.reinitializations) << what;
}

constexpr double kFinal = 2.5;

class Determinism : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(Determinism, SameDiagramSameSettingsSameBits) {
  SimulatorConfig config;
  config.integrator = GetParam();
  config.rtol = 1e-8;
  config.atol = 1e-10;

  // 1. Two simulators on one diagram.
  const Hybrid h1 = MakeHybrid("hybrid");
  SimRun first, second;
  {
    Simulator sim(*h1.diagram, config);
    first = Simulate(h1, sim, kFinal);
  }
  {
    Simulator sim(*h1.diagram, config);
    second = Simulate(h1, sim, kFinal);
  }
  ExpectIdentical(first, second, "two simulators, one diagram");

  // The run is a real hybrid run: bounces, samples, noise, many steps.
  EXPECT_GE(first.stats.witness_events, 3);
  EXPECT_EQ(first.stats.discrete_updates, 51 + 84);  // zoh: t = 0, 0.05, ..., 2.5; noise: 0, 0.03, ..., 2.49
  EXPECT_GT(first.stats.steps, 50);
  EXPECT_GT(first.times.size(), 50u);

  // 2. A second Build of the same description, with the heap laid out
  //    differently (addresses must not leak into the order of anything).
  std::vector<std::unique_ptr<double[]>> ballast;
  for (int k = 0; k < 64; ++k) ballast.emplace_back(new double[static_cast<size_t>(17 * k + 3)]);
  const Hybrid h2 = MakeHybrid("hybrid");
  const auto& s1 = internal::DiagramAccess::schedule(*h1.diagram);
  const auto& s2 = internal::DiagramAccess::schedule(*h2.diagram);
  ASSERT_EQ(s2.size(), s1.size());
  for (size_t p = 0; p < s1.size(); ++p) {
    EXPECT_EQ(s2[p].leaf, s1[p].leaf);
    EXPECT_EQ(s2[p].port, s1[p].port);
  }
  {
    Simulator sim(*h2.diagram, config);
    ExpectIdentical(first, Simulate(h2, sim, kFinal), "second Build");
  }

  // 3. One simulator, restarted from a copy of its initial context, in two
  //    AdvanceTo calls instead of one: the same trajectory at the end.
  {
    Simulator sim(*h1.diagram, config);
    auto initial = sim.get_context().Clone();
    sim.AdvanceTo(1.0);
    sim.get_mutable_context().SetFrom(*initial);
    h1.logger->GetMutableLog(sim.get_mutable_context()).Clear();
    sim.Initialize();
    SimRun again = Simulate(h1, sim, kFinal);
    EXPECT_TRUE(SameBits(first.times, again.times)) << "restarted run";
    EXPECT_TRUE(SameBits(first.values, again.values)) << "restarted run";
    EXPECT_TRUE(SameBits(first.final_state, again.final_state)) << "restarted run";
  }

  // 4. A simulator on a clone of another simulator's context.
  {
    Simulator donor(*h1.diagram, config);
    Simulator sim(*h1.diagram, donor.get_context().Clone(), config);
    ExpectIdentical(first, Simulate(h1, sim, kFinal), "cloned context");
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, Determinism,
                         ::testing::Values(IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams,
                                           IntegratorKind::kArkodeErk, IntegratorKind::kArkodeEsdirk),
                         [](const ::testing::TestParamInfo<IntegratorKind>& info) {
                           return to_string(info.param);
                         });

}  // namespace
}  // namespace blockwork
