// The figures of a study (studies/study_plot.h, `blockwork sweep --plot`):
// figures/<metric>.dat holds exactly results.csv's numbers, one block per
// curve of the other grid axes' values (one panel per value of the last
// axis when there are more than 12 curves), failed cases and values that
// are not finite left out and counted in the title; a study without a
// grid is a histogram; the SVGs are SVG and listed by run.json; without
// gnuplot nothing is written and a note says so.
#include <blockwork/framework/helper_program.h>
#include <blockwork/io/numbers.h>
#include <blockwork/studies/run_study.h>
#include <blockwork/studies/study_plot.h>

#include "studies/study_test_files.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace blockwork::studies {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using blockwork::test::ReadFileText;

// results.csv as rows of cells: RFC 4180 quoting, written here apart from
// the reader under test.
std::vector<std::vector<std::string>> Csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (quoted && line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') row.back() += line[++i];
      else if (line[i] == '"') quoted = !quoted;
      else if (line[i] == ',' && !quoted) row.emplace_back();
      else row.back() += line[i];
    }
    rows.push_back(row);
  }
  return rows;
}

// A block of a .dat file: its comment lines, and its rows split at spaces.
struct Block {
  std::vector<std::string> comments;
  std::vector<std::vector<std::string>> rows;
};

// The blocks of a .dat file, separated by blank lines.
std::vector<Block> Blocks(const std::string& text) {
  std::vector<Block> out(1);
  std::istringstream in(text);
  bool blank = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      blank = true;
      continue;
    }
    if (blank) out.emplace_back();
    blank = false;
    if (line[0] == '#') {
      out.back().comments.push_back(line);
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream words(line);
    for (std::string w; words >> w;) cells.push_back(w);
    out.back().rows.push_back(cells);
  }
  return out;
}

bool HaveGnuplot() { return !FindProgram("gnuplot").empty(); }

bool IsSvg(const std::string& text) { return text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0; }

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = blockwork::test::FreshFolder("studies_plot", name);
    test::WriteFile(dir_, "exp.yaml", test::ExponentialDiagram());
  }
  StudyFile Load(const std::string& body) {
    const std::string head = "blockwork_study: 1\nname: plot\ndiagram: exp.yaml\n";
    return LoadStudyFile(test::WriteFile(dir_, "study.yaml", head + body));
  }
  StudySummary Run(const StudyFile& study, std::ostream* notes = nullptr) {
    StudyOptions options;
    options.out = (dir_ / "out").string();
    options.threads = 2;
    options.plot = true;
    options.notes = notes;
    return RunStudy(study, options);
  }
  fs::path dir_;
};

// x' = k x from x0: k = 13.5 from 2 passes the state limit 1e6 (2 e^13.5 =
// 1.46e6), from 1 it does not (7.3e5).
const char* kGrid = R"(
parameters:
  - {path: k.k, values: [-1, 0.5, 13.5]}
  - {path: x.initial_value, values: [1, 2]}
)";

TEST_F(PlotTest, TheDataHoldResultsNumbersOneCurvePerValueOfTheOtherAxisWithoutTheFailedCase) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed: --plot writes nothing";
  const StudyFile study = Load(kGrid);
  std::ostringstream notes;
  const StudySummary s = Run(study, &notes);
  EXPECT_EQ(notes.str(), "");
  const fs::path out = dir_ / "out";
  const std::vector<std::vector<std::string>> results = Csv(ReadFileText(out / "results.csv"));
  ASSERT_EQ(results.size(), 7u);
  ASSERT_EQ(results[0][3], "x_end");
  for (long id = 0; id < 6; ++id)
    EXPECT_EQ(results[static_cast<std::size_t>(id) + 1][6], id == 5 ? "failed" : "completed") << id;

  // x_end: block 0 the cases from x0 = 1 (0, 2, 4), block 1 those from
  // x0 = 2 (1, 3; case 5 failed), each row case, k, x_end as in results.csv.
  const std::vector<Block> blocks = Blocks(ReadFileText(out / "figures" / "x_end.dat"));
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].comments.back(), "# initial_value = 1");
  EXPECT_EQ(blocks[1].comments.back(), "# initial_value = 2");
  const std::vector<std::vector<long>> ids{{0, 2, 4}, {1, 3}};
  for (std::size_t b = 0; b < 2; ++b) {
    ASSERT_EQ(blocks[b].rows.size(), ids[b].size());
    for (std::size_t r = 0; r < ids[b].size(); ++r) {
      const std::vector<std::string>& row = blocks[b].rows[r];
      const std::vector<std::string>& result = results[static_cast<std::size_t>(ids[b][r]) + 1];
      ASSERT_EQ(row.size(), 3u);
      EXPECT_EQ(row[0], std::to_string(ids[b][r]));
      EXPECT_EQ(row[1], result[1]);  // k
      EXPECT_EQ(row[2], result[3]);  // x_end, the same text
      const double k = io::ParseNumber(row[1], "k"), x0 = static_cast<double>(b + 1);
      EXPECT_NEAR(io::ParseNumber(row[2], "x_end"), x0 * std::exp(k), 1e-7 * x0 * std::exp(k));
    }
  }
  // lag_end[1] (the second component) is the file lag_end_1.dat.
  const std::vector<Block> lag = Blocks(ReadFileText(out / "figures" / "lag_end_1.dat"));
  ASSERT_EQ(lag.size(), 2u);
  ASSERT_EQ(lag[1].rows.size(), 2u);
  EXPECT_EQ(lag[1].rows[1][2], results[4][5]);
  EXPECT_NEAR(io::ParseNumber(lag[1].rows[1][2], "lag"), 3 * (1 - std::exp(-2.0)), 1e-7);

  // The figures: SVG, the failed case counted in the title, all listed by run.json.
  const std::vector<std::string> names{"x_end", "lag_end_0", "lag_end_1"};
  for (const std::string& n : names) {
    const std::string svg = ReadFileText(out / "figures" / (n + ".svg"));
    EXPECT_TRUE(IsSvg(svg)) << n << ": " << svg.substr(0, 40);
    EXPECT_THAT(svg, HasSubstr("1 of 6 cases left out (1 failed)")) << n;
    EXPECT_THAT(svg, HasSubstr("initial_value = 2")) << n;  // the legend
  }
  std::vector<std::string> expected{"results.csv", "timing.csv", "study.json", StudyRecorder::kJournal};
  for (const std::string& n : names) {
    expected.push_back("figures/" + n + ".dat");
    expected.push_back("figures/" + n + ".svg");
  }
  expected.push_back(kRunMarker);
  EXPECT_EQ(s.written, expected);
  EXPECT_EQ(CheckRunDirectory(out.string(), StudyRunLayout()), "");
  const std::string marker = ReadFileText(out / kRunMarker);
  for (const std::string& n : names) EXPECT_THAT(marker, HasSubstr("\"figures/" + n + ".svg\""));
  EXPECT_EQ(blockwork::test::SortedEntries(out / "figures"),
            (std::vector<std::string>{"lag_end_0.dat", "lag_end_0.svg", "lag_end_1.dat", "lag_end_1.svg", "x_end.dat",
                                      "x_end.svg"}));
}

TEST_F(PlotTest, QuotedCellsAreReadAndAValueThatIsNotFiniteIsLeftOut) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed: --plot writes nothing";
  const StudyFile study = Load(kGrid);
  const StudyLayout layout = MakeStudyLayout(study);
  // Written by hand: a message with a comma and quotes, a NaN of a
  // completed case (1), a failed case (5) with a quoted message.
  const std::string results =
      layout.results_header() + "\n" +
      "0,-1,1,0.25,1,2,completed,1,10,20,\n"
      "1,-1,2,nan,1.5,2.5,completed,1,10,20,\"x_end: no sample, \"\"really\"\"\"\n"
      "2,0.5,1,1e-07,3,4,stopped,0.5,10,20,\n"
      "3,0.5,2,-2.5,5,6,completed,1,10,20,\n"
      "4,13.5,1,1e+300,7,8,completed,1,10,20,\n"
      "5,13.5,2,,,,failed,0.95,10,20,\"diverged at t = 0.95, |x| > 1e6\"\n";
  std::ostringstream notes;
  const std::vector<std::string> written = PlotStudy(study, layout, results, (dir_ / "out").string(), &notes);
  EXPECT_EQ(notes.str(), "");
  EXPECT_EQ(written, (std::vector<std::string>{"figures/x_end.dat", "figures/x_end.svg", "figures/lag_end_0.dat",
                                               "figures/lag_end_0.svg", "figures/lag_end_1.dat",
                                               "figures/lag_end_1.svg"}));
  const std::string data = ReadFileText(dir_ / "out" / "figures" / "x_end.dat");
  const std::vector<Block> x = Blocks(data);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0].comments.back(), "# initial_value = 1");
  using Rows = std::vector<std::vector<std::string>>;
  EXPECT_EQ(x[0].rows, (Rows{{"0", "-1", "0.25"}, {"2", "0.5", "1e-07"}, {"4", "13.5", "1e+300"}}));
  EXPECT_EQ(x[1].comments, std::vector<std::string>{"# initial_value = 2"});
  EXPECT_EQ(x[1].rows, (std::vector<std::vector<std::string>>{{"3", "0.5", "-2.5"}}));
  const std::vector<Block> lag = Blocks(ReadFileText(dir_ / "out" / "figures" / "lag_end_1.dat"));
  ASSERT_EQ(lag.size(), 2u);
  EXPECT_EQ(lag[1].rows, (std::vector<std::vector<std::string>>{{"1", "-1", "2.5"}, {"3", "0.5", "6"}}));
  const std::string svg = ReadFileText(dir_ / "out" / "figures" / "x_end.svg");
  EXPECT_TRUE(IsSvg(svg));
  EXPECT_THAT(svg, HasSubstr("1 of 6 cases left out (1 failed); 1 value not finite"));
  EXPECT_THAT(ReadFileText(dir_ / "out" / "figures" / "lag_end_0.svg"), HasSubstr("1 of 6 cases left out (1 failed)<"));

  // A row cut short, or a case whose values are not the grid's, is refused by name.
  EXPECT_THAT(blockwork::test::ErrorOf([&] {
                PlotStudy(study, layout, layout.results_header() + "\n0,-1,1,0.25\n", (dir_ / "bad").string(), nullptr);
              }),
              HasSubstr("results.csv line 2: 4 cells, expected 11"));
  EXPECT_THAT(blockwork::test::ErrorOf([&] {
                PlotStudy(study, layout, layout.results_header() + "\n0,-1,2,0.25,1,2,completed,1,10,20,\n",
                          (dir_ / "bad").string(), nullptr);
              }),
              HasSubstr("x.initial_value is '2', expected '1' for case 0"));
}

TEST_F(PlotTest, MoreThanTwelveCurvesMakeOnePanelPerValueOfTheLastAxis) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed: --plot writes nothing";
  // 3 x 5 x 3: 15 combinations of tau and x0, so 3 panels (x0) of 5 curves (tau).
  const StudyFile study = Load(R"(
parameters:
  - {path: k.k, range: {from: 0.25, to: 1, points: 3, spacing: log}}
  - {path: lag.tau, values: [0.25, 0.5, 1, 2, 4]}
  - {path: x.initial_value, values: [1, 2, 3]}
)");
  EXPECT_TRUE(study.parameters[0].log_spacing);
  EXPECT_FALSE(study.parameters[1].log_spacing);
  EXPECT_EQ(study.parameters[0].values, (std::vector<std::string>{"0.25", "0.5", "1"}));
  Run(study);
  const fs::path out = dir_ / "out";
  const std::vector<std::vector<std::string>> results = Csv(ReadFileText(out / "results.csv"));
  ASSERT_EQ(results.size(), 46u);
  const std::vector<Block> blocks = Blocks(ReadFileText(out / "figures" / "lag_end_0.dat"));
  ASSERT_EQ(blocks.size(), 15u);
  const std::vector<std::string> taus{"0.25", "0.5", "1", "2", "4"};
  for (std::size_t b = 0; b < 15; ++b) {
    const std::size_t panel = b / 5, curve = b % 5;
    EXPECT_EQ(blocks[b].comments.back(), "# tau = " + taus[curve] + " (panel initial_value = " +
                                             std::to_string(panel + 1) + ")");
    ASSERT_EQ(blocks[b].rows.size(), 3u);
    for (std::size_t r = 0; r < 3; ++r) {
      // Case id = (k index * 5 + tau index) * 3 + x0 index: the first axis outermost.
      const std::size_t id = (r * 5 + curve) * 3 + panel;
      EXPECT_EQ(blocks[b].rows[r][0], std::to_string(id));
      EXPECT_EQ(blocks[b].rows[r][1], results[id + 1][1]);
      EXPECT_EQ(blocks[b].rows[r][2], results[id + 1][5]);  // lag_end[0]
    }
  }
  const std::string svg = ReadFileText(out / "figures" / "lag_end_0.svg");
  EXPECT_TRUE(IsSvg(svg));
  for (const char* title : {"initial_value = 1", "initial_value = 2", "initial_value = 3", "tau = 0.25", "tau = 4"})
    EXPECT_THAT(svg, HasSubstr(title));
  EXPECT_EQ(CheckRunDirectory(out.string(), StudyRunLayout()), "");
}

TEST_F(PlotTest, AStudyWithoutAGridIsAHistogramOfEachMetric) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed: --plot writes nothing";
  const StudyFile study = Load(R"(
parameters:
  - {path: lag.tau, uniform: [0.25, 1]}
samples: 16
seed: 3
)");
  Run(study);
  const fs::path out = dir_ / "out";
  const std::vector<std::vector<std::string>> results = Csv(ReadFileText(out / "results.csv"));
  ASSERT_EQ(results.size(), 17u);
  // lag_end[0]: the 16 values as results.csv has them, then sqrt(16) = 4
  // bins from the least value to the largest, holding every case once.
  const std::vector<Block> lag = Blocks(ReadFileText(out / "figures" / "lag_end_0.dat"));
  ASSERT_EQ(lag.size(), 2u);
  ASSERT_EQ(lag[0].rows.size(), 16u);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t r = 0; r < 16; ++r) {
    EXPECT_EQ(lag[0].rows[r], (std::vector<std::string>{std::to_string(r), results[r + 1][3]}));
    const double v = io::ParseNumber(results[r + 1][3], "lag");
    const double tau = io::ParseNumber(results[r + 1][1], "tau");
    EXPECT_NEAR(v, 2 * (1 - std::exp(-1 / tau)), 1e-7);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  ASSERT_EQ(lag[1].rows.size(), 4u);
  EXPECT_EQ(io::ParseNumber(lag[1].rows[0][0], "low"), lo);
  EXPECT_EQ(io::ParseNumber(lag[1].rows[3][1], "high"), hi);
  long total = 0;
  for (std::size_t b = 0; b < 4; ++b) {
    const double a = io::ParseNumber(lag[1].rows[b][0], "low"), z = io::ParseNumber(lag[1].rows[b][1], "high");
    EXPECT_NEAR(z - a, (hi - lo) / 4, 1e-12);
    long in = 0;
    for (std::size_t r = 0; r < 16; ++r) {
      const double v = io::ParseNumber(lag[0].rows[r][1], "v");
      in += v >= a && (v < z || (b == 3 && v <= z));
    }
    EXPECT_EQ(lag[1].rows[b][2], std::to_string(in)) << "bin " << b;
    total += in;
  }
  EXPECT_EQ(total, 16);
  // x_end = e to the solver's tolerance (its steps depend on tau): 4 bins too.
  const std::vector<Block> x = Blocks(ReadFileText(out / "figures" / "x_end.dat"));
  ASSERT_EQ(x.size(), 2u);
  ASSERT_EQ(x[1].rows.size(), 4u);
  EXPECT_NEAR(io::ParseNumber(x[1].rows[0][0], "low"), std::exp(1.0), 1e-7);

  // One value in every case: one bin around it (10 % of the value wide).
  const StudyLayout layout = MakeStudyLayout(study);
  std::string same = layout.results_header() + "\n";
  for (int id = 0; id < 16; ++id)
    same += std::to_string(id) + "," + results[static_cast<std::size_t>(id) + 1][1] + ",2.5,1,2,completed,1,10,20,\n";
  PlotStudy(study, layout, same, (dir_ / "same").string(), nullptr);
  const std::vector<Block> one = Blocks(ReadFileText(dir_ / "same" / "figures" / "x_end.dat"));
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].rows.size(), 16u);
  EXPECT_EQ(one[1].rows, (std::vector<std::vector<std::string>>{{"2.375", "2.625", "16"}}));
  EXPECT_TRUE(IsSvg(ReadFileText(dir_ / "same" / "figures" / "x_end.svg")));
  EXPECT_TRUE(IsSvg(ReadFileText(out / "figures" / "lag_end_0.svg")));
  EXPECT_THAT(ReadFileText(out / "figures" / "lag_end_0.svg"), HasSubstr("lag_end[0] over 16 cases"));
  EXPECT_EQ(CheckRunDirectory(out.string(), StudyRunLayout()), "");
}

// PATH for the scope of one test.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() {
    if (had_) ::setenv("PATH", old_.c_str(), 1);
    else ::unsetenv("PATH");
  }

 private:
  bool had_{false};
  std::string old_;
};

TEST_F(PlotTest, WithoutGnuplotNothingIsWrittenAndANoteSaysSo) {
  const StudyFile study = Load(kGrid);
  std::ostringstream notes;
  StudySummary s;
  {
    const fs::path empty = dir_ / "no_programs";
    fs::create_directories(empty);
    const ScopedPath path(empty.string());
    ASSERT_EQ(FindProgram("gnuplot"), "");
    s = Run(study, &notes);
  }
  EXPECT_EQ(notes.str(), "note: gnuplot not found; no figures (install gnuplot-nox)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "figures"));
  EXPECT_EQ(s.written, (std::vector<std::string>{"results.csv", "timing.csv", "study.json", StudyRecorder::kJournal,
                                                 kRunMarker}));
  EXPECT_EQ(CheckRunDirectory((dir_ / "out").string(), StudyRunLayout()), "");
}

}  // namespace
}  // namespace blockwork::studies
