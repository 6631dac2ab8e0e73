// Study files (studies/study_file.h): what they read, and each error with
// the position it names.
#include <blockwork/studies/study_file.h>

#include "studies/study_test_files.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork::studies {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using blockwork::test::ErrorOf;

class StudyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = blockwork::test::FreshFolder("studies_file", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram());
  }
  StudyFile Parse(const std::string& body) {
    return LoadStudyFile(test::WriteFile(dir_, "study.yaml", "blockwork_study: 1\ndiagram: exp.yaml\n" + body));
  }
  std::string ErrorIn(const std::string& body) { return ErrorOf([&] { Parse(body); }); }
  std::filesystem::path dir_;
};

TEST_F(StudyFileTest, ReadsGridAxesAndCountsTheCases) {
  const StudyFile s = Parse(R"(
parameters:
  - {path: k.k, values: [-1, 0.5, 2]}
  - {path: x.initial_value, range: {from: 1, to: 3, points: 5}}
  - {path: lag.tau, range: {from: 0.01, to: 100, points: 5, spacing: log}}
)");
  EXPECT_EQ(s.name, "study");  // the file's stem
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(s.parameters[0].kind, ParameterAxis::Kind::kValues);
  EXPECT_EQ(s.parameters[0].values, (std::vector<std::string>{"-1", "0.5", "2"}));
  EXPECT_EQ(s.parameters[1].values, (std::vector<std::string>{"1", "1.5", "2", "2.5", "3"}));
  // Log spacing: the end points exactly, the inner ones 10^k.
  EXPECT_EQ(s.parameters[2].values.front(), "0.01");
  EXPECT_EQ(s.parameters[2].values.back(), "100");
  EXPECT_NEAR(std::stod(s.parameters[2].values[2]), 1.0, 1e-15);
  EXPECT_EQ(s.parameters[2].size, 1);  // the file gives lag.tau one number (for both entries)
  EXPECT_EQ(CaseCount(s), 3 * 5 * 5);
  EXPECT_EQ(s.samples, 1);
  EXPECT_EQ(s.metrics.size(), 2u);  // the diagram file's
  ASSERT_EQ(s.files_read.size(), 2u);
  EXPECT_THAT(s.files_read[1], HasSubstr("exp.yaml"));
}

TEST_F(StudyFileTest, AVectorParameterTakesOneNumberForEveryEntryOrOneDrawPerEntry) {
  const StudyFile s = Parse(R"(
samples: 4
parameters:
  - {path: c.value, uniform: [0, 1]}
  - {path: lag.initial_value, normal: {mean: 0, std: 1}, per_entry: true}
)");
  EXPECT_EQ(s.parameters[0].size, 2);  // c.value is [2, 3] in the file
  EXPECT_EQ(s.parameters[0].columns(), (std::vector<std::string>{"c.value"}));
  EXPECT_EQ(s.parameters[1].columns(), (std::vector<std::string>{"lag.initial_value"}));  // not in the file: size unknown
  EXPECT_EQ(CaseCount(s), 4);
}

TEST_F(StudyFileTest, ReadsDrawsSamplingMetricsAndLimits) {
  const StudyFile s = Parse(R"(
name: mc
seed: 42
t_final: 0.5
samples: 8
sampling: latin_hypercube
parameters:
  - {path: k.k, values: [-1, 1]}
  - {path: x.initial_value, log_uniform: [0.1, 10]}
  - {path: c.value, uniform: [0, 1], per_entry: true}
metrics:
  - {name: x_peak, kind: max_abs, of: x.y}
diagram_metrics: false
limits: {max_steps: 1000, max_rhs_evaluations: 5000, wall_s: 60}
)");
  EXPECT_EQ(s.name, "mc");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(*s.t_final, 0.5);
  EXPECT_EQ(s.sampling, Sampling::kLatinHypercube);
  EXPECT_EQ(CaseCount(s), 16);
  EXPECT_EQ(s.parameters[2].columns(), (std::vector<std::string>{"c.value[0]", "c.value[1]"}));
  ASSERT_EQ(s.metrics.size(), 1u);
  EXPECT_EQ(s.metrics[0].name, "x_peak");
  EXPECT_EQ(s.limits.max_steps, 1000);
  EXPECT_EQ(s.limits.max_rhs_evaluations, 5000);
  EXPECT_EQ(s.limits.wall_s, 60.0);
}

TEST_F(StudyFileTest, ErrorsNameTheFileLineAndColumn) {
  const std::string f = (dir_ / "study.yaml").string();
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, valeus: [1]}\n"),
              AllOf(StartsWith(f + ":4:"), HasSubstr("unknown key 'valeus'"), HasSubstr("did you mean 'values'")));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: kk.k, values: [1]}\n"),
              AllOf(StartsWith(f + ":4:"), HasSubstr("no block 'kk' in diagram 'exponential'")));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.gain, values: [1]}\n"),
              HasSubstr("block type 'gain' has no parameter 'gain'"));
  // A value the block rejects is found when the file is read, at the value.
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: lag.tau, values: [0.5, -1]}\n"), AllOf(StartsWith(f + ":4:"), HasSubstr("tau")));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, values: [1], uniform: [0, 1]}\n"), HasSubstr("two ways"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, uniform: [0, 1]}\n"), HasSubstr("needs 'samples'"));
  EXPECT_THAT(ErrorIn("samples: 3\nparameters:\n  - {path: k.k, values: [1]}\n"), HasSubstr("would repeat identical cases"));
  EXPECT_THAT(ErrorIn("sampling: latin_hypercube\nparameters:\n  - {path: k.k, values: [1]}\n"),
              HasSubstr("Latin hypercube needs a random parameter"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, uniform: [1, 0]}\nsamples: 2\n"), HasSubstr("low end must be below"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, log_uniform: [0, 1]}\nsamples: 2\n"), HasSubstr("must be > 0"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, normal: {mean: 0, std: 0}}\nsamples: 2\n"), HasSubstr("std must be > 0"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, values: [1]}\nmetrics:\n  - {name: m, kind: max, of: k.y}\n"),
              HasSubstr("metric 'm' reads 'k.y', which the log section does not log"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, values: [1]}\n  - {path: k.k, values: [2]}\n"), HasSubstr("varied twice"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, range: {from: 0, to: 1, points: 0}}\n"), HasSubstr("points"));
  EXPECT_THAT(ErrorIn("parameters:\n  - {path: k.k, range: {from: 1, to: 2, points: 5000}}\n"
                      "  - {path: x.initial_value, range: {from: 1, to: 2, points: 5000}}\n"),
              HasSubstr("more than 10000000"));
  EXPECT_THAT(ErrorIn("t_final: 1\n"), HasSubstr("needs 'parameters'"));
  EXPECT_THAT(ErrorOf([&] { LoadStudyFile(test::WriteFile(dir_, "s.yaml", "diagram: nothing.yaml\nparameters: []\n")); }),
              HasSubstr("no such file"));
  EXPECT_THAT(ErrorOf([&] { LoadStudyFile((dir_ / "absent.yaml").string()); }), HasSubstr("cannot read study file"));
}

TEST_F(StudyFileTest, AStudyWithoutAnEndTimeNeedsOneFromTheDiagramFile) {
  test::WriteFile(dir_, "open.yaml", test::ExponentialDiagram("{rtol: 1e-8}"));
  const std::string text = "diagram: open.yaml\nparameters:\n  - {path: k.k, values: [1]}\n";
  EXPECT_THAT(ErrorOf([&] { LoadStudyFile(test::WriteFile(dir_, "s.yaml", text)); }), HasSubstr("no end time"));
  EXPECT_EQ(*LoadStudyFile(test::WriteFile(dir_, "s.yaml", text + "t_final: 2\n")).t_final, 2.0);
}

}  // namespace
}  // namespace blockwork::studies
