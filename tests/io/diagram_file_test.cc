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

#include <blockwork/io/run.h>

#include "support/test_folders.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace blockwork::io {
namespace {

// The complete example of docs/diagram-files.md runs and gives the closed form.
TEST(DiagramFile, TheDocumentedExampleRuns) {
  const std::string doc = test::ReadFileText(std::string(BLOCKWORK_SOURCE_DIR) + "/docs/diagram-files.md");
  const std::size_t start = doc.find("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const std::size_t end = doc.find("```", start + 8);
  const DiagramFile file = ParseDiagramFile(doc.substr(start + 8, end - start - 8), "diagram-files.md");
  const RunResult r = RunDiagramFile(file);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  const LoggedData::Signal* y = r.logged.Find("plant.y");
  ASSERT_NE(y, nullptr);
  ASSERT_EQ(r.logged.times.size(), 7u);
  for (std::size_t k = 0; k < r.logged.times.size(); ++k) {
    // initial_state overrides the integrator's 0.5: x(0) = 0.25.
    const double x = 2.0 / 3.0 + (0.25 - 2.0 / 3.0) * std::exp(-3.0 * r.logged.times[k]);
    EXPECT_NEAR(y->columns[0][k], x, 1e-8);
  }
  ASSERT_EQ(r.metrics.size(), 2u);
  EXPECT_NEAR(r.metrics[0].value, 2.0 / 3.0 + (0.25 - 2.0 / 3.0) * std::exp(-4.5), 1e-8);
  // y − a.y = y − 3 y = −2 y, largest in magnitude at t = 1.5 (y rises toward 2/3).
  EXPECT_NEAR(r.metrics[1].value, 2.0 * r.metrics[0].value, 1e-12);
}

// A variant file edits its base in the builder's order: removed blocks and
// their connections go, added ones are appended, `set` changes parameters.
TEST(DiagramFile, AVariantEditsItsBase) {
  const std::string dir = ::testing::TempDir() + "/variant_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/base.yaml") << kLag;
  std::ofstream(dir + "/variant.yaml") << R"(
base: base.yaml
remove: [source]
add:
  - {name: source, type: constant, parameters: {value: 4}}
  - {name: plant/b, type: gain, parameters: {k: 1}}
connect: ["source.y -> plant.u", "plant/x.y -> plant/b.u"]
set: {plant/a.k: 2, plant/x.initial_value: [1]}
)";
  const DiagramFile v = LoadDiagramFile(dir + "/variant.yaml");
  ASSERT_EQ(v.diagram.blocks.size(), 2u);
  EXPECT_EQ(v.diagram.blocks[0].name, "plant");  // kept, then the re-added source
  EXPECT_EQ(v.diagram.blocks[1].name, "source");
  EXPECT_EQ(v.diagram.blocks[1].numbers.at("value"), std::vector<double>{4});
  EXPECT_EQ(v.diagram.blocks[0].diagram->blocks.back().name, "b");
  EXPECT_EQ(v.diagram.blocks[0].diagram->FindBlock("a")->numbers.at("k"), std::vector<double>{2});
  ASSERT_EQ(v.diagram.connections.size(), 1u);
  EXPECT_EQ(v.files_read.size(), 2u);
  // x' = -2 x + 4 from 1: x(1.5) = 2 - e^{-3}.
  const RunResult r = RunDiagramFile(v);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_NEAR(r.logged.Find("plant.y")->columns[0].back(), 2.0 - std::exp(-3.0), 1e-8);
}

}  // namespace
}  // namespace blockwork::io
