// Case generation (studies/cases.h): the grid's order, draws that depend on
// (study seed, case id) alone, their distributions, the Latin hypercube's
// strata, per-entry draws and seeds.
#include <blockwork/studies/cases.h>

#include <blockwork/io/numbers.h>

#include "studies/study_test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace blockwork::studies {
namespace {

class CasesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = blockwork::test::FreshFolder("studies_cases", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram());
  }
  StudyFile Parse(const std::string& body) {
    return LoadStudyFile(test::WriteFile(dir_, "study.yaml", "diagram: exp.yaml\n" + body));
  }
  static double Cell(const StudyCase& c, std::size_t k) { return io::ParseNumber(c.cells[k], "cell"); }
  std::filesystem::path dir_;
};

TEST_F(CasesTest, TheGridRunsWithTheFirstAxisOutermost) {
  const std::vector<StudyCase> cases = GenerateCases(Parse(R"(
parameters:
  - {path: k.k, values: [-1, 1]}
  - {path: c.value, range: {from: 0, to: 2, points: 3}}
)"));
  ASSERT_EQ(cases.size(), 6u);
  const std::vector<std::vector<std::string>> cells{{"-1", "0"}, {"-1", "1"}, {"-1", "2"},
                                                    {"1", "0"},  {"1", "1"},  {"1", "2"}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(cases[i].id, static_cast<long>(i));
    EXPECT_EQ(cases[i].cells, cells[i]);
  }
  // A number given to the 2-vector c.value goes to both entries.
  EXPECT_EQ(cases[4].settings[1].path, "c.value");
  EXPECT_EQ(cases[4].settings[1].value, "[1, 1]");
  EXPECT_EQ(cases[4].settings[0].value, "1");
}

TEST_F(CasesTest, ACasesDrawsDependOnTheStudySeedAndItsIdAlone) {
  const std::string axes = "parameters:\n  - {path: x.initial_value, uniform: [2, 5]}\n  - {path: k.k, normal: {mean: 1, std: 0.1}}\n";
  const std::vector<StudyCase> ten = GenerateCases(Parse("samples: 10\nseed: 7\n" + axes));
  const std::vector<StudyCase> twenty = GenerateCases(Parse("samples: 20\nseed: 7\n" + axes));
  const std::vector<StudyCase> other = GenerateCases(Parse("samples: 10\nseed: 8\n" + axes));
  for (std::size_t i = 0; i < ten.size(); ++i) {
    EXPECT_EQ(ten[i].cells, twenty[i].cells) << "case " << i;  // more cases change no case
    EXPECT_NE(ten[i].cells, other[i].cells) << "case " << i;   // another seed changes every case
  }
  EXPECT_EQ(GenerateCases(Parse("samples: 10\nseed: 7\n" + axes))[3].cells, ten[3].cells);
  // The generator itself is fixed: a change to it would change every study's cases.
  EXPECT_EQ(CaseBits(1, 0, 0), 12793040940332582595ULL);
  EXPECT_EQ(CaseUniform(1, 0, 0), static_cast<double>(CaseBits(1, 0, 0) >> 11) * 0x1.0p-53 + 0x1.0p-54);
}

TEST_F(CasesTest, DrawsFollowTheirDistributions) {
  const std::vector<StudyCase> cases = GenerateCases(Parse(R"(
samples: 20000
parameters:
  - {path: x.initial_value, uniform: [2, 5]}
  - {path: k.k, normal: {mean: 1, std: 0.1}}
  - {path: lag.tau, log_uniform: [0.01, 100]}
)"));
  double sum_u = 0, lo_u = 1e9, hi_u = -1e9, sum_n = 0, sum_n2 = 0, sum_log = 0;
  long below_1 = 0;
  for (const StudyCase& c : cases) {
    const double u = Cell(c, 0), n = Cell(c, 1), l = Cell(c, 2);
    sum_u += u;
    lo_u = std::min(lo_u, u);
    hi_u = std::max(hi_u, u);
    sum_n += n;
    sum_n2 += (n - 1) * (n - 1);
    sum_log += std::log10(l);
    ASSERT_GT(l, 0.01);
    ASSERT_LT(l, 100.0);
    if (l < 1) ++below_1;
  }
  const double N = static_cast<double>(cases.size());
  // Uniform on [2, 5]: mean 3.5 (standard error 0.006), inside the interval.
  EXPECT_NEAR(sum_u / N, 3.5, 0.03);
  EXPECT_GT(lo_u, 2.0);
  EXPECT_LT(hi_u, 5.0);
  EXPECT_LT(lo_u, 2.01);
  EXPECT_GT(hi_u, 4.99);
  // Normal(1, 0.1): mean and standard deviation (standard errors 0.0007, 0.0005).
  EXPECT_NEAR(sum_n / N, 1.0, 0.003);
  EXPECT_NEAR(std::sqrt(sum_n2 / N), 0.1, 0.002);
  // Log-uniform on [0.01, 100]: log10 uniform on [-2, 2]; half the draws below 1.
  EXPECT_NEAR(sum_log / N, 0.0, 0.05);
  EXPECT_NEAR(static_cast<double>(below_1) / N, 0.5, 0.02);
}

TEST_F(CasesTest, ALatinHypercubePutsOneSampleInEveryStratumOfEveryDimension) {
  const long n = 50;
  const StudyFile study = Parse(R"(
samples: 50
sampling: latin_hypercube
seed: 3
parameters:
  - {path: k.k, values: [-1, 1]}
  - {path: x.initial_value, uniform: [0, 1]}
  - {path: c.value, uniform: [10, 20], per_entry: true}
)");
  const std::vector<StudyCase> cases = GenerateCases(study);
  ASSERT_EQ(cases.size(), 100u);
  for (long g = 0; g < 2; ++g) {        // each grid point gets the whole hypercube
    for (std::size_t column : {1u, 2u, 3u}) {
      const double lo = column == 1 ? 0.0 : 10.0, width = column == 1 ? 1.0 : 10.0;
      std::set<long> strata;
      for (long s = 0; s < n; ++s) {
        const double x = Cell(cases[static_cast<std::size_t>(g * n + s)], column);
        strata.insert(static_cast<long>(std::floor((x - lo) / width * static_cast<double>(n))));
      }
      EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << "column " << column;
      EXPECT_EQ(*strata.begin(), 0);
      EXPECT_EQ(*strata.rbegin(), n - 1);
    }
  }
  // The two entries of c.value are separate dimensions: different orders.
  EXPECT_NE(cases[0].cells[2], cases[0].cells[3]);
  EXPECT_EQ(cases[0].settings[2].value, "[" + cases[0].cells[2] + ", " + cases[0].cells[3] + "]");
}

TEST_F(CasesTest, SeedsAreIntegersBelow2To32ThatDifferFromCaseToCase) {
  test::WriteFile(dir_, "noise.yaml", R"(
blocks:
  - {name: n, type: gaussian_noise, parameters: {std: 1, period: 0.1, seed: 5}}
simulation: {t_final: 1}
log: {period: 0.1, ports: [n.y]}
)");
  const StudyFile study =
      LoadStudyFile(test::WriteFile(dir_, "seeds.yaml", "diagram: noise.yaml\nsamples: 100\nparameters:\n  - {path: n.seed, seed: random}\n"));
  std::set<std::string> seen;
  for (const StudyCase& c : GenerateCases(study)) {
    const double s = io::ParseNumber(c.cells[0], "seed");
    EXPECT_EQ(s, std::floor(s));
    EXPECT_GE(s, 0.0);
    EXPECT_LT(s, 4294967296.0);
    EXPECT_EQ(c.settings[0].value, c.cells[0]);
    seen.insert(c.cells[0]);
  }
  EXPECT_EQ(seen.size(), 100u);
}

}  // namespace
}  // namespace blockwork::studies
