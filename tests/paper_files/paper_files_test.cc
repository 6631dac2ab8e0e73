// The shipped paper files (diagrams/paper/*.yaml) run bit-identically to the
// C++ build of the same variant: the same trace bytes, the same step count,
// the same ending and message. And their metrics equal the C++ run's.
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/run.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

namespace blockwork {
namespace {

const std::string kFolder = std::string(BLOCKWORK_SOURCE_DIR) + "/diagrams/paper/";

// Trace columns of RunClosedLoop and the logged port entry each one is.
const std::vector<std::pair<std::string, std::string>> kColumns = {
    {"q1", "robot_environment.q[0]"},         {"q2", "robot_environment.q[1]"},
    {"theta1", "robot_environment.theta[0]"}, {"theta2", "robot_environment.theta[1]"},
    {"thetadot1", "robot_environment.thetad[0]"}, {"thetadot2", "robot_environment.thetad[1]"},
    {"tau_j1", "robot_environment.tau_j[0]"}, {"tau_j2", "robot_environment.tau_j[1]"},
    {"tau_j_dot1", "robot_environment.tau_j_dot[0]"}, {"tau_j_dot2", "robot_environment.tau_j_dot[1]"},
    {"x", "robot_environment.x[0]"},          {"y", "robot_environment.x[1]"},
    {"f_n", "robot_environment.F_n[1]"},      {"f_t", "robot_environment.F_t[0]"},
    {"mu", "robot_environment.mu[0]"},        {"x_d", "controller.x_d[0]"},
    {"y_d", "controller.x_d[1]"},             {"F_d", "controller.F_d[0]"},
    {"x1_hat1", "controller.x1_hat[0]"},      {"x1_hat2", "controller.x1_hat[1]"},
    {"x2_hat1", "controller.x2_hat[0]"},      {"x2_hat2", "controller.x2_hat[1]"},
    {"u1", "controller.u[0]"},                {"u2", "controller.u[1]"},
    {"mu_hat", "controller.mu_hat[0]"},       {"p_hat1", "controller.p_hat[0]"},
    {"p_hat5", "controller.p_hat[4]"},        {"qd1", "robot_environment.qd[0]"},
    {"tau_j_meas1", "robot_environment.tau_j_meas[0]"}, {"tau_md1", "controller.tau_md[0]"},
    {"contact", "robot_environment.contact[0]"}};

struct FileRun {
  io::RunResult result;
  std::map<std::string, std::vector<double>> columns;  // "port[i]" -> samples
};

FileRun RunFile(const std::string& variant, double t_final) {
  const io::DiagramFile file = io::LoadDiagramFile(kFolder + variant + ".yaml");
  io::RunSettings settings;
  settings.t_final = t_final;
  FileRun run{io::RunDiagramFile(file, settings), {}};
  for (const io::LoggedData::Signal& s : run.result.logged.signals) {
    for (int i = 0; i < s.size(); ++i) run.columns[s.path + "[" + std::to_string(i) + "]"] = s.columns[i];
  }
  return run;
}

double Metric(const io::RunResult& r, const std::string& name) {
  for (const io::MetricValue& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

// The trace as CSV text over the columns both runs have (NaN in the C++
// trace: a signal the variant lacks, which the file then does not log).
std::string Csv(const std::vector<double>& t, const std::vector<const std::vector<double>*>& columns) {
  std::string out;
  for (std::size_t k = 0; k < t.size(); ++k) {
    out += io::FormatNumber(t[k]);
    for (const auto* c : columns) out += "," + io::FormatNumber((*c)[k]);
    out += "\n";
  }
  return out;
}

class PaperFile : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperFile, RunsBitIdenticallyToTheCppBuild) {
  const std::string variant = GetParam();
  const bool noisy = variant == "torque_sensor_noise_capped" || variant == "torque_sensor_noise_no_observer";
  const double t_final = noisy ? 0.5 : 10.0;
  diagrams::ClosedLoopOptions options = diagrams::ClosedLoopOptions::Defaults();
  options.variant = variant;
  diagrams::RunOptions run_options;
  run_options.t_final = t_final;
  const diagrams::RunResult cpp = diagrams::RunClosedLoop(options, run_options);
  const FileRun file = RunFile(variant, t_final);

  const io::RunResult& r = file.result;
  EXPECT_EQ(r.stats.steps, cpp.stats.steps);
  EXPECT_EQ(r.stats.rhs_evals, cpp.stats.rhs_evals);
  EXPECT_EQ(r.t_reached, cpp.t_reached);
  EXPECT_EQ(r.status == io::RunStatus::kCompleted ? "completed" : r.reason, cpp.status);
  const std::vector<double>& file_t = r.logged.times;
  // Same samples: the trace rows against the file's logged columns.
  std::vector<double> t;
  for (const auto& row : cpp.trace.rows) t.push_back(row[cpp.trace.column("t")]);
  ASSERT_EQ(file_t, t);
  std::vector<std::vector<double>> cpp_columns;
  std::vector<const std::vector<double>*> file_columns;
  int compared = 0;
  for (const auto& [name, port] : kColumns) {
    std::vector<double> c;
    for (const auto& row : cpp.trace.rows) c.push_back(row[cpp.trace.column(name)]);
    const bool missing = !c.empty() && std::isnan(c.front());
    auto it = file.columns.find(port);
    if (missing) {
      EXPECT_EQ(it, file.columns.end()) << port << " is logged by the file but not by the C++ trace";
      continue;
    }
    ASSERT_NE(it, file.columns.end()) << port << " is not logged by " << variant << ".yaml";
    cpp_columns.push_back(std::move(c));
    file_columns.push_back(&it->second);
    ++compared;
  }
  std::vector<const std::vector<double>*> cpp_pointers;
  for (const auto& c : cpp_columns) cpp_pointers.push_back(&c);
  EXPECT_GE(compared, 19);
  EXPECT_EQ(Csv(file_t, file_columns), Csv(t, cpp_pointers)) << variant;

  // The file's metrics are the C++ run's (docs/model.md §10), where it has the signals.
  if (cpp.completed && t_final == 10.0) {
    const diagrams::Metrics m = diagrams::ComputeMetrics(cpp.trace);
    EXPECT_EQ(Metric(r, "x_error_max"), m.x_err.max_1_10);
    EXPECT_NEAR(Metric(r, "x_error_rms"), m.x_err.rms_1_10, 1e-12 * m.x_err.rms_1_10);
    EXPECT_EQ(Metric(r, "force_error_max"), m.force_err.max_1_10);
    EXPECT_NEAR(Metric(r, "force_error_rms"), m.force_err.rms_1_10, 1e-12 * m.force_err.rms_1_10);
    if (m.tau_dot_err.available) {
      EXPECT_EQ(Metric(r, "tau_dot_error_max"), m.tau_dot_err.max_1_10);
    }
    EXPECT_EQ(Metric(r, "max_abs_u_1_10"), m.max_abs_u_1_10);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryVariant, PaperFile,
                         ::testing::ValuesIn(diagrams::VariantRegistry::BuiltIn().names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace blockwork

namespace blockwork {
namespace {

// SaveDiagram's contract on the paper loop: what is saved loads into the
// same diagram (every block, parameter, connection and export), and saving
// that again gives the same text.
TEST(PaperFileSave, SavedLoopReloadsIntoTheSameDiagram) {
  diagrams::ClosedLoopOptions options = diagrams::ClosedLoopOptions::Defaults();
  options.variant = "measured_friction";
  const diagrams::ClosedLoop loop = diagrams::BuildClosedLoop(options);
  const std::string path = ::testing::TempDir() + "/paper_saved.yaml";
  io::SaveDiagram(*loop.diagram, path);
  const io::DiagramFile loaded = io::LoadDiagramFile(path);
  const io::BuiltDiagram built = io::BuildDiagram(loaded);
  ASSERT_EQ(built.diagram->leaves().size(), loop.diagram->leaves().size());
  for (std::size_t k = 0; k < loop.diagram->leaves().size(); ++k) {
    EXPECT_EQ(built.diagram->leaves()[k]->path_name(), loop.diagram->leaves()[k]->path_name());
  }
  io::DiagramFile again;
  again.diagram = io::DescribeDiagram(*built.diagram);
  io::DiagramFile first;
  first.diagram = io::DescribeDiagram(*loop.diagram);
  EXPECT_EQ(io::FormatDiagramFile(again), io::FormatDiagramFile(first));
  // The same derivatives at the initial state, bit for bit.
  auto c1 = loop.diagram->CreateDefaultContext();
  auto c2 = built.diagram->CreateDefaultContext();
  Vector d1(loop.diagram->num_continuous_states()), d2(built.diagram->num_continuous_states());
  loop.diagram->CalcTimeDerivatives(*c1, d1);
  built.diagram->CalcTimeDerivatives(*c2, d2);
  ASSERT_EQ(d1.size(), d2.size());
  for (int i = 0; i < d1.size(); ++i) EXPECT_EQ(d1[i], d2[i]) << i;
}

}  // namespace
}  // namespace blockwork
