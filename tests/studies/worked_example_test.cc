// The shipped worked example (diagrams/paper/studies/gains.yaml), cut down
// through the C++ API to a 2 x 2 x 1 grid and 1.5 s, run on two threads:
// every case completes with finite metrics, and each case's metrics are bit
// for bit those of one run of the paper's nominal.yaml with the case's
// values set (`blockwork run nominal.yaml --set ...` by hand).
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/run.h>
#include <blockwork/studies/run_study.h>

#include "support/test_folders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace blockwork::studies {
namespace {

// The cells of a results.csv line whose cells hold no comma (no message).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

TEST(WorkedExample, ACaseOfTheGainsStudyIsTheNominalRunWithItsValues) {
  const std::string source = BLOCKWORK_SOURCE_DIR;
  StudyFile study = LoadStudyFile(source + "/diagrams/paper/studies/gains.yaml");
  ASSERT_EQ(study.parameters.size(), 3u);
  EXPECT_EQ(CaseCount(study), 75);
  EXPECT_TRUE(study.parameters[0].log_spacing);  // r: 25 .. 100, log spaced
  // 2 x 2 x 1: the first two values of r and lambda_r, the first of gamma_r.
  study.parameters[0].values.resize(2);
  study.parameters[1].values.resize(2);
  study.parameters[2].values.resize(1);
  // The metrics' window is [1, 10] s: 1.5 s leaves half a second in it.
  const double t_final = 1.5;
  study.t_final = t_final;
  ASSERT_EQ(CaseCount(study), 4);

  const std::filesystem::path out = blockwork::test::FreshFolder("studies_worked_example", "gains") / "out";
  StudyOptions options;
  options.out = out.string();
  options.threads = 2;
  const StudySummary s = RunStudy(study, options);
  EXPECT_EQ(s.counts[static_cast<int>(CaseStatus::kCompleted)], 4);
  EXPECT_EQ(CheckRunDirectory(out.string(), StudyRunLayout()), "");

  const StudyLayout layout = MakeStudyLayout(study);
  const std::size_t metrics = layout.metric_columns.size();
  ASSERT_EQ(metrics, 7u);  // x, force and tau_dot errors (max, rms), max |u|
  std::istringstream csv(blockwork::test::ReadFileText(out / "results.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, layout.results_header());
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) rows.push_back(Cells(line));
  ASSERT_EQ(rows.size(), 4u);

  // Case id = (r index * 2 + lambda_r index) * 1 + gamma_r index.
  const std::vector<std::vector<std::string>> values{
      {"25", "125", "0.05"}, {"25", "176.77669529663694", "0.05"}, {"35.35533905932737", "125", "0.05"},
      {"35.35533905932737", "176.77669529663694", "0.05"}};
  const std::vector<StudyCase> cases = GenerateCases(study);
  ASSERT_EQ(cases.size(), 4u);
  const std::string nominal = source + "/diagrams/paper/nominal.yaml";
  EXPECT_EQ(study.diagram_path, nominal);
  for (std::size_t k = 0; k < 4; ++k) {
    const std::vector<std::string>& row = rows[k];
    ASSERT_EQ(row.size(), 1 + 3 + metrics + 5) << k;
    EXPECT_EQ(row[0], std::to_string(k));
    EXPECT_EQ(std::vector<std::string>(row.begin() + 1, row.begin() + 4), values[k]) << k;
    EXPECT_EQ(row[4 + metrics], "completed") << k;
    EXPECT_EQ(row[5 + metrics], "1.5") << k;  // t_reached

    // The run by hand: nominal.yaml with the case's --set values, to 1.5 s.
    io::DiagramFile file = io::LoadDiagramFile(nominal);
    for (const io::ParameterSetting& setting : cases[k].settings)
      io::SetParameter(file, setting, io::StandardBlockRegistry());
    io::RunSettings settings;
    settings.t_final = t_final;
    const io::RunResult by_hand = io::RunDiagramFile(file, settings);
    ASSERT_EQ(by_hand.status, io::RunStatus::kCompleted) << by_hand.reason;
    ASSERT_EQ(by_hand.metrics.size(), metrics);
    for (std::size_t m = 0; m < metrics; ++m) {
      EXPECT_EQ(by_hand.metrics[m].name, layout.metric_columns[m]);
      const double v = io::ParseNumber(row[4 + m], layout.metric_columns[m]);
      EXPECT_TRUE(std::isfinite(v)) << layout.metric_columns[m] << " of case " << k;
      EXPECT_EQ(v, by_hand.metrics[m].value) << layout.metric_columns[m] << " of case " << k;
    }
    EXPECT_EQ(row[6 + metrics], std::to_string(by_hand.stats.steps)) << k;
    EXPECT_EQ(row[7 + metrics], std::to_string(by_hand.stats.rhs_evals)) << k;
  }
  // A larger R, a smaller force error: the direction the full study shows.
  const std::size_t force_rms = 3;
  ASSERT_EQ(layout.metric_columns[force_rms], "force_error_rms");
  EXPECT_LT(io::ParseNumber(rows[2][4 + force_rms], "f"), io::ParseNumber(rows[0][4 + force_rms], "f"));
}

}  // namespace
}  // namespace blockwork::studies
