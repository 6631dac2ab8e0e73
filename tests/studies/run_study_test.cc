// Running studies (studies/run_study.h): a case's row is the run a user
// would make by hand; failing, diverging, too slow and invalid cases are
// rows and the study goes on; any number of threads gives the same
// results.csv; the journal resumes a killed study, drops a torn line and
// refuses a study whose files changed.
#include <blockwork/studies/run_study.h>

#include <blockwork/io/numbers.h>
#include <blockwork/io/run.h>

#include "studies/study_test_files.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace blockwork::studies {
namespace {

using ::testing::HasSubstr;
using blockwork::test::ErrorOf;
using blockwork::test::ReadFileText;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The cells of a CSV line without quoted commas.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

class RunStudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = blockwork::test::FreshFolder("studies", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    diagram_ = test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram());
  }
  std::string Write(const std::string& body) {
    return test::WriteFile(dir_, "study.yaml", "blockwork_study: 1\ndiagram: exp.yaml\n" + body);
  }
  StudySummary Run(const StudyFile& study, const std::string& out, int threads, bool resume = false) {
    StudyOptions options;
    options.out = (dir_ / out).string();
    options.threads = threads;
    options.resume = resume;
    return RunStudy(study, options);
  }
  std::string Results(const std::string& out) { return ReadFileText(dir_ / out / "results.csv"); }
  std::filesystem::path dir_;
  std::string diagram_;
};

TEST_F(RunStudyTest, ACaseIsTheRunOfTheFileWithItsValues) {
  const StudyFile study = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, values: [-1, 0.5, 2]}
  - {path: lag.tau, values: [0.25, 1]}
)"));
  const StudyLayout layout = MakeStudyLayout(study);
  EXPECT_EQ(layout.parameter_columns, (std::vector<std::string>{"k.k", "lag.tau"}));
  EXPECT_EQ(layout.metric_columns, (std::vector<std::string>{"x_end", "lag_end[0]", "lag_end[1]"}));
  EXPECT_EQ(layout.results_header(), "case,k.k,lag.tau,x_end,lag_end[0],lag_end[1],status,t_reached,steps,rhs_evaluations,message");
  const std::vector<StudyCase> cases = GenerateCases(study);
  for (const StudyCase& c : cases) {
    const CaseRecord r = RunCase(study, layout, c);
    EXPECT_EQ(r.status, CaseStatus::kCompleted) << r.row;
    const std::vector<std::string> cells = Cells(r.row);
    ASSERT_EQ(cells.size(), 11u) << r.row;
    EXPECT_EQ(cells[0], std::to_string(c.id));
    const double k = io::ParseNumber(cells[1], "k"), tau = io::ParseNumber(cells[2], "tau");
    EXPECT_NEAR(io::ParseNumber(cells[3], "x_end"), std::exp(k), 1e-7 * std::exp(k));
    EXPECT_NEAR(io::ParseNumber(cells[4], "lag"), 2 * (1 - std::exp(-1 / tau)), 1e-7);
    EXPECT_NEAR(io::ParseNumber(cells[5], "lag"), 3 * (1 - std::exp(-1 / tau)), 1e-7);
    EXPECT_EQ(cells[6], "completed");
    EXPECT_EQ(cells[7], "1");
    // Bit for bit the run of the whole file (every port logged) with the same settings.
    const io::RunResult by_hand = io::RunDiagramFile(io::LoadDiagramFile(diagram_, c.settings));
    EXPECT_EQ(cells[3], io::FormatNumber(by_hand.metrics[0].value));
    EXPECT_EQ(cells[5], io::FormatNumber(by_hand.metrics[2].value));
    EXPECT_EQ(cells[8], std::to_string(by_hand.stats.steps));
    EXPECT_EQ(cells[9], std::to_string(by_hand.stats.rhs_evals));
  }
}

TEST_F(RunStudyTest, ACaseRunnerPutsBackWhatACaseSet) {
  const StudyFile study = LoadStudyFile(Write("parameters:\n  - {path: k.k, values: [-1, 2]}\n"));
  const StudyLayout layout = MakeStudyLayout(study);
  const std::vector<StudyCase> cases = GenerateCases(study);
  StudyCase plain;  // sets nothing: the file as it is (k = 1)
  plain.id = 7;
  StudyCase rejected = cases[0];  // a value the block rejects, after one it takes
  rejected.settings = {{"lag.tau", "0.25"}, {"lag.tau", "-1"}};
  CaseRunner runner(study, layout);
  const std::string first = runner.Run(plain).row;
  EXPECT_EQ(runner.Run(cases[1]).row, RunCase(study, layout, cases[1]).row);
  EXPECT_EQ(runner.Run(rejected).status, CaseStatus::kInvalid);
  EXPECT_EQ(runner.Run(plain).row, first);  // neither k = 2 nor tau = 0.25 stayed
  EXPECT_THAT(first, HasSubstr(",completed,1,"));
  EXPECT_NEAR(io::ParseNumber(Cells(first)[1], "x_end"), std::exp(1.0), 1e-7);  // no parameter cells: [1]
}

TEST_F(RunStudyTest, TroubleInACaseIsItsRowAndTheStudyGoesOn) {
  const StudyFile study = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, values: [-1, 50, 1]}
  - {path: lag.tau, normal: {mean: 0.5, std: 1}}
samples: 6
seed: 11
)"));
  const StudySummary s = Run(study, "out", 2);
  EXPECT_EQ(s.total, 18);
  EXPECT_EQ(s.ran, 18);
  const std::vector<std::string> rows = Lines(Results("out"));
  ASSERT_EQ(rows.size(), 19u);
  long invalid = 0, failed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> c = Cells(rows[i]);
    const double tau = io::ParseNumber(c[2], "tau");
    const std::string status = c[6];
    if (tau <= 0) {
      // The block rejects the draw: the case is invalid, its message names the parameter.
      EXPECT_EQ(status, "invalid") << rows[i];
      EXPECT_THAT(rows[i], HasSubstr("tau"));
      EXPECT_EQ(c[3], "");  // no metric
      ++invalid;
    } else if (c[1] == "50") {
      // x = e^{50 t} passes the state limit 1e6 at t = ln(1e6)/50 = 0.276 s.
      EXPECT_EQ(status, "failed") << rows[i];
      EXPECT_THAT(rows[i], HasSubstr("diverged at t = 0.27"));
      EXPECT_NEAR(io::ParseNumber(c[7], "t"), std::log(1e6) / 50, 0.01);
      ++failed;
    } else {
      EXPECT_EQ(status, "completed") << rows[i];
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(failed, 0);
  EXPECT_EQ(s.counts[static_cast<int>(CaseStatus::kInvalid)], invalid);
  EXPECT_EQ(s.counts[static_cast<int>(CaseStatus::kFailed)], failed);
  EXPECT_EQ(s.counts[static_cast<int>(CaseStatus::kCompleted)], 18 - invalid - failed);
}

TEST_F(RunStudyTest, TheStepBoundDecidesTooSlowTheSameOnEveryRun) {
  const StudyFile study = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, values: [-1, -100]}
limits: {max_steps: 300}
)"));
  const StudyLayout layout = MakeStudyLayout(study);
  const std::vector<StudyCase> cases = GenerateCases(study);
  const CaseRecord slow = RunCase(study, layout, cases[1]);  // stiff: many more steps
  EXPECT_EQ(slow.status, CaseStatus::kTooSlow) << slow.row;
  EXPECT_THAT(slow.row, HasSubstr("too slow: 301 integrator steps by t = "));
  EXPECT_THAT(slow.row, HasSubstr("over the limit max_steps = 300"));
  EXPECT_EQ(RunCase(study, layout, cases[1]).row, slow.row);
  EXPECT_EQ(RunCase(study, layout, cases[0]).status, CaseStatus::kCompleted);

  // The RHS bound, checked every 16 steps: stopped soon after it is passed.
  const StudyFile by_rhs = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, values: [-1, -100]}
limits: {max_rhs_evaluations: 300}
)"));
  const CaseRecord r = RunCase(by_rhs, MakeStudyLayout(by_rhs), GenerateCases(by_rhs)[1]);
  EXPECT_EQ(r.status, CaseStatus::kTooSlow) << r.row;
  const std::size_t at = r.row.find("too slow: ");
  ASSERT_NE(at, std::string::npos) << r.row;
  const long rhs = std::stol(r.row.substr(at + 10));
  EXPECT_GT(rhs, 300);
  EXPECT_LT(rhs, 300 + 16 * 3);  // a step takes one to three evaluations here
  EXPECT_THAT(r.row, HasSubstr("right-hand-side evaluations by t = "));
  EXPECT_EQ(RunCase(by_rhs, MakeStudyLayout(by_rhs), GenerateCases(by_rhs)[0]).status, CaseStatus::kCompleted);
}

TEST_F(RunStudyTest, AnyNumberOfThreadsWritesTheSameResults) {
  const StudyFile study = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, values: [-2, -1, 0, 1]}
  - {path: x.initial_value, uniform: [0.5, 1.5]}
samples: 5
)"));
  const StudySummary one = Run(study, "one", 1);
  const StudySummary three = Run(study, "three", 3);
  EXPECT_EQ(three.threads, 3);
  ASSERT_EQ(Lines(Results("one")).size(), 21u);
  EXPECT_EQ(Results("one"), Results("three"));
  EXPECT_EQ(CheckRunDirectory((dir_ / "three").string(), StudyRunLayout()), "");
  // timing.csv: one row per case, in case order, with the thread that ran it.
  const std::vector<std::string> timing = Lines(ReadFileText(dir_ / "three" / "timing.csv"));
  ASSERT_EQ(timing.size(), 21u);
  EXPECT_EQ(timing[0], "case,rank,thread,build_s,run_s");
  for (std::size_t i = 1; i < timing.size(); ++i) EXPECT_EQ(Cells(timing[i])[0], std::to_string(i - 1));
  const std::string json = ReadFileText(dir_ / "three" / "study.json");
  EXPECT_THAT(json, HasSubstr("\"cases\": 20, \"completed\": 20"));
  EXPECT_THAT(json, HasSubstr("\"threads\": 3"));
  EXPECT_THAT(json, HasSubstr("\"sha256\": \"" + Sha256Hex(ReadFileText(diagram_)) + "\""));
  EXPECT_THAT(json, HasSubstr("\"kind\": \"uniform\", \"low\": 0.5, \"high\": 1.5"));
}

// A study stopped after `done` cases: the journal as a killed run leaves it.
void Interrupt(const StudyFile& study, const std::string& dir, long done) {
  const StudyLayout layout = MakeStudyLayout(study);
  StudyRecorder recorder(study, layout, dir, false);
  const std::vector<StudyCase> cases = GenerateCases(study);
  for (long id = 0; id < done; ++id) recorder.Record(RunCase(study, layout, cases[static_cast<std::size_t>(id)]));
}

TEST_F(RunStudyTest, AResumedStudyRunsOnlyWhatIsMissingAndWritesTheSameResults) {
  const StudyFile study = LoadStudyFile(Write(R"(
parameters:
  - {path: k.k, range: {from: -2, to: 1, points: 4}}
  - {path: lag.tau, values: [0.25, 0.5, 1]}
)"));
  Run(study, "whole", 2);
  const std::string dir = (dir_ / "cut").string();
  Interrupt(study, dir, 5);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "cut" / "results.csv"));
  // A fresh start into the unfinished folder is refused: it would lose the journal.
  EXPECT_THAT(ErrorOf([&] { Run(study, "cut", 2); }), HasSubstr("holds an unfinished study"));
  // A kill during a write: the last line torn; and a corrupt line before it.
  const std::string journal = (dir_ / "cut" / StudyRecorder::kJournal).string();
  std::string text = ReadFileText(journal);
  const std::size_t third = text.find("case\t2\t");
  ASSERT_NE(third, std::string::npos);
  text[third + 12] = text[third + 12] == '9' ? '8' : '9';  // case 2's row, changed
  text += "case\t5\tcompleted\t5,0.5,0.25,1.2";                   // case 5, torn
  std::ofstream(journal, std::ios::binary) << text;
  EXPECT_EQ(JournaledStudyPath(dir), std::filesystem::absolute(study.path).lexically_normal().string());

  const StudySummary s = Run(study, "cut", 2, true);
  EXPECT_EQ(s.resumed, 4);  // cases 0, 1, 3, 4
  EXPECT_EQ(s.ran, 8);      // case 2 again, and 5..11
  EXPECT_EQ(Results("cut"), Results("whole"));
  EXPECT_EQ(CheckRunDirectory(dir, StudyRunLayout()), "");
  // A finished study is not resumed.
  EXPECT_THAT(ErrorOf([&] { Run(study, "cut", 2, true); }), HasSubstr("is finished"));
}

TEST_F(RunStudyTest, OutputThatCannotBeWrittenLeavesTheJournalToWriteItFrom) {
  const StudyFile study = LoadStudyFile(Write("parameters:\n  - {path: k.k, values: [-1, 1, 2]}\n"));
  Interrupt(study, (dir_ / "out").string(), 3);  // every case journaled
  std::filesystem::create_directories(dir_ / "out" / "results.csv" / "in_the_way");
  try {
    Run(study, "out", 1, true);
    ADD_FAILURE() << "no StudyOutputError";
  } catch (const StudyOutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("results.csv"));
    EXPECT_THAT(e.what(), HasSubstr("every case is in the journal"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / kRunMarker));
  std::filesystem::remove_all(dir_ / "out" / "results.csv");
  const StudySummary s = Run(study, "out", 1, true);
  EXPECT_EQ(s.ran, 0);
  EXPECT_EQ(s.resumed, 3);
  EXPECT_EQ(Lines(Results("out")).size(), 4u);
}

TEST_F(RunStudyTest, ResumingAfterAChangeToAFileTheStudyReadIsRefused) {
  const std::string path = Write("parameters:\n  - {path: k.k, values: [-1, 1, 2]}\n");
  const StudyFile study = LoadStudyFile(path);
  Interrupt(study, (dir_ / "cut").string(), 1);
  test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram("{t_final: 2}"));  // the diagram file changed
  const StudyFile changed = LoadStudyFile(path);
  EXPECT_THAT(ErrorOf([&] { Run(changed, "cut", 1, true); }),
              AllOf(HasSubstr("cannot resume"), HasSubstr("exp.yaml' changed since the study began")));
  // The study file itself.
  test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram());
  Write("parameters:\n  - {path: k.k, values: [-1, 1, 3]}\n");
  EXPECT_THAT(ErrorOf([&] { Run(LoadStudyFile(path), "cut", 1, true); }), HasSubstr("study.yaml' changed since"));
  // As it was: resumes.
  Write("parameters:\n  - {path: k.k, values: [-1, 1, 2]}\n");
  EXPECT_EQ(Run(LoadStudyFile(path), "cut", 1, true).resumed, 1);
  EXPECT_THAT(ErrorOf([&] { Run(study, "nothing", 1, true); }), HasSubstr("holds no study journal"));
}

}  // namespace
}  // namespace blockwork::studies
