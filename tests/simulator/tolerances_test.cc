// SimulatorConfig's absolute tolerances: atol, atol_per_state and
// atol_by_system (by the path of a leaf or sub-diagram) resolve into one
// value per state (Simulator::absolute_tolerances), which the integrator gets.
#include <blockwork/framework/diagram_builder.h>
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace blockwork::simtest {
namespace {

// top = { pair = { fast (2 states), slow (1) }, solo (1), source (no state) };
// leaf order fast, slow, solo, source: states 0-1 fast, 2 slow, 3 solo.
std::unique_ptr<Diagram> Nested() {
  DiagramBuilder inner("pair");
  Matrix fast(2, 2);
  fast << 0, 1, -400, -4;  // a stiff-ish damped oscillator, 20 rad/s
  inner.AddSystem<LinearOde>("fast", fast, (Vector(2) << 1.0, 0.0).finished());
  inner.AddSystem<LinearOde>("slow", -Matrix::Identity(1, 1), Vector::Constant(1, 2.0));
  DiagramBuilder top("top");
  top.AddSystem(inner.Build());
  top.AddSystem<LinearOde>("solo", -0.5 * Matrix::Identity(1, 1), Vector::Constant(1, 1.0));
  top.AddSystem<TimeSource>("source", [](double) { return 1.0; });  // no state
  return top.Build();
}

SimulatorConfig Config() {
  SimulatorConfig c;
  c.rtol = 1e-6;
  c.atol = 1e-8;
  return c;
}

TEST(SimulatorTolerances, BySystemSetsTheStatesOfThatLeafOrSubDiagramInOrder) {
  const auto d = Nested();
  SimulatorConfig c = Config();
  EXPECT_EQ(Simulator(*d, c).absolute_tolerances(), Vector::Constant(4, 1e-8));
  c.atol_by_system = {{"pair", 1e-4}, {"pair/slow", 1e-6}, {"solo", 1e-5}};
  const Simulator sim(*d, c);
  EXPECT_EQ(sim.absolute_tolerances(), (Vector(4) << 1e-4, 1e-4, 1e-6, 1e-5).finished());
  // A later entry overrides an earlier one.
  c.atol_by_system = {{"pair/slow", 1e-6}, {"pair", 1e-4}};
  EXPECT_EQ(Simulator(*d, c).absolute_tolerances(), (Vector(4) << 1e-4, 1e-4, 1e-4, 1e-8).finished());
  // On top of atol_per_state.
  c.atol_per_state = (Vector(4) << 1e-9, 2e-9, 3e-9, 4e-9).finished();
  c.atol_by_system = {{"pair/fast", 1e-3}};
  EXPECT_EQ(Simulator(*d, c).absolute_tolerances(), (Vector(4) << 1e-3, 1e-3, 3e-9, 4e-9).finished());
}

TEST(SimulatorTolerances, BySystemIsExactlyTheEquivalentPerStateVector) {
  const auto d = Nested();
  SimulatorConfig by_name = Config();
  by_name.atol_by_system = {{"pair/fast", 1e-4}};
  SimulatorConfig by_position = Config();
  by_position.atol_per_state = (Vector(4) << 1e-4, 1e-4, 1e-8, 1e-8).finished();
  Simulator a(*d, by_name), b(*d, by_position), uniform(*d, Config());
  a.AdvanceTo(2.0);
  b.AdvanceTo(2.0);
  uniform.AdvanceTo(2.0);
  EXPECT_EQ(a.stats().steps, b.stats().steps);
  EXPECT_EQ(a.get_context().continuous_state(), b.get_context().continuous_state());
  // And it reaches the integrator: the oscillator's looser tolerance takes
  // fewer steps than the uniform one.
  EXPECT_LT(a.stats().steps, uniform.stats().steps);
}

TEST(SimulatorTolerances, BySystemOnALeafSimulatedAloneUsesItsName) {
  LinearOde leaf("decay", -Matrix::Identity(2, 2), Vector::Ones(2));
  SimulatorConfig c = Config();
  c.atol_by_system = {{"decay", 1e-3}};
  EXPECT_EQ(Simulator(leaf, c).absolute_tolerances(), Vector::Constant(2, 1e-3));
  c.atol_by_system = {{"other", 1e-3}};
  EXPECT_EQ(test::ErrorOf([&] { Simulator sim(leaf, c); }),
            "SimulatorConfig.atol_by_system['other']: no such system; the simulated system is the leaf 'decay'");
}

TEST(SimulatorTolerances, BySystemErrorsNameTheEntry) {
  const auto d = Nested();
  SimulatorConfig c = Config();
  c.atol_by_system = {{"pair/fats", 1e-4}};
  EXPECT_THAT(test::ErrorOf([&] { Simulator sim(*d, c); }),
              testing::AllOf(testing::HasSubstr("SimulatorConfig.atol_by_system['pair/fats']: no such system in 'top'"),
                             testing::HasSubstr("'fast', 'slow'")));  // the valid names at that level
  c.atol_by_system = {{"source", 1e-4}};
  EXPECT_EQ(test::ErrorOf([&] { Simulator sim(*d, c); }),
            "SimulatorConfig.atol_by_system['source']: 'top/source' has no continuous state");
  c.atol_by_system = {{"solo", -1.0}};
  EXPECT_EQ(test::ErrorOf([&] { Simulator sim(*d, c); }),
            "SimulatorConfig.atol_by_system['solo'] = -1 is invalid: must be finite and >= 0");
  c.rtol = 0;
  c.atol_by_system = {{"solo", 0.0}};
  EXPECT_THAT(test::ErrorOf([&] { Simulator sim(*d, c); }),
              testing::HasSubstr("SimulatorConfig.atol_by_system['solo'] = 0 is invalid: must be > 0 when rtol = 0"));
}

}  // namespace
}  // namespace blockwork::simtest
