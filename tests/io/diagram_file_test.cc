// Diagram files: load, build, simulate, save and reload (io/diagram_file.h).
#include <blockwork/io/diagram_file.h>

#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::io {
namespace {

// x' = -a x + u, u = 2: x(t) = 2/a + (x0 - 2/a) e^{-a t}.
const char* kLag = R"(
blockwork: 1
name: lag_loop
blocks:
  - name: source
    type: constant
    parameters: {value: 2}
  - name: plant
    diagram:
      blocks:
        - {name: sum, type: adder, parameters: {signs: "+-", size: 1}}
        - {name: x, type: integrator, parameters: {initial_value: 0.5}}
        - {name: a, type: gain, parameters: {k: 3}}
      connections:
        - "sum.y -> x.u"
        - "x.y -> a.u"
        - "a.y -> sum.u1"
      inputs:
        - {name: u, to: sum.u0}
      outputs:
        - {name: y, from: x.y}
connections:
  - "source.y -> plant.u"
simulation:
  integrator: bdf
  rtol: 1e-10
  atol: 1e-12
  t_final: 1.5
log:
  period: 0.25
  ports: [plant.y, plant/a.y]
)";

TEST(DiagramFile, LoadsBuildsAndSimulatesAnAnalyticLoop) {
  const DiagramFile file = ParseDiagramFile(kLag, "lag.yaml");
  ASSERT_EQ(file.diagram.name, "lag_loop");
  ASSERT_EQ(file.diagram.blocks.size(), 2u);
  EXPECT_EQ(file.diagram.blocks[1].diagram->blocks[1].numbers.at("initial_value"), std::vector<double>{0.5});
  EXPECT_EQ(file.diagram.connections[0].where.line, 23);
  BuiltDiagram built = BuildDiagram(file);
  ASSERT_EQ(built.logged.size(), 2u);
  EXPECT_EQ(built.logged[1].logger->path_name(), "lag_loop/plant/log_1");
  Simulator sim(*built.diagram, file.simulation.config);
  sim.Initialize();
  sim.AdvanceTo(*file.simulation.t_final);
  const SignalLog& log = built.logged[0].logger->GetLog(sim.get_context());
  ASSERT_EQ(log.num_samples(), 7);
  for (int k = 0; k < log.num_samples(); ++k) {
    const double t = log.times()[k];
    const double x = 2.0 / 3.0 + (0.5 - 2.0 / 3.0) * std::exp(-3.0 * t);
    EXPECT_NEAR(log.value(k)[0], x, 1e-8) << "t = " << t;
  }
}

TEST(DiagramFile, SavedDiagramReloadsEqual) {
  const DiagramFile file = ParseDiagramFile(kLag, "lag.yaml");
  const std::string text = FormatDiagramFile(file);
  const DiagramFile again = ParseDiagramFile(text, "saved.yaml");
  EXPECT_EQ(FormatDiagramFile(again), text);
}

}  // namespace
}  // namespace blockwork::io
