// Metrics of diagram files (io/metrics.h) on signals whose every sample is
// known: exact values for each kind, window and component rule, NaN with a
// note for an empty window, and the errors for what cannot be evaluated.
#include <blockwork/io/metrics.h>

#include <blockwork/framework/simulator.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork::io {
namespace {

using Kind = MetricDescription::Kind;
using ::testing::HasSubstr;

// t = 0, 0.25, ..., 2 (exact in binary); src.y = [t, -2 t], ref.y = [1].
LoggedData Ramps() {
  LoggedData d;
  LoggedData::Signal y{"src.y", {{}, {}}}, r{"ref.y", {{}}};
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.25 * k;
    d.times.push_back(t);
    y.columns[0].push_back(t);
    y.columns[1].push_back(-2 * t);
    r.columns[0].push_back(1.0);
  }
  d.signals = {y, r};
  return d;
}

MetricDescription Metric(const std::string& name, Kind kind, const std::string& of, const std::string& minus = "",
                         double t_begin = -INFINITY, double t_end = INFINITY, bool each = false) {
  MetricDescription m;
  m.name = name;
  m.kind = kind;
  m.of = of;
  m.minus = minus;
  m.t_begin = t_begin;
  m.t_end = t_end;
  m.components = each ? MetricDescription::Components::kEach : MetricDescription::Components::kMax;
  m.where = {"test.yaml", 7, 5};
  return m;
}

double One(const MetricDescription& m, const LoggedData& d) {
  const std::vector<MetricValue> v = EvaluateMetric(m, d);
  EXPECT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].name, m.name);
  EXPECT_EQ(v[0].note, "");
  return v[0].value;
}

TEST(Metrics, EachKindOnKnownSamples) {
  const LoggedData d = Ramps();
  // The max over the components of each component's value.
  EXPECT_EQ(One(Metric("a", Kind::kMax, "src.y"), d), 2.0);      // max(2, 0)
  EXPECT_EQ(One(Metric("b", Kind::kMin, "src.y"), d), 0.0);      // max(0, -4)
  EXPECT_EQ(One(Metric("c", Kind::kMaxAbs, "src.y"), d), 4.0);   // max(2, 4)
  EXPECT_EQ(One(Metric("d", Kind::kFinal, "src.y[1]"), d), -4.0);
  EXPECT_EQ(One(Metric("e", Kind::kMin, "src.y[1]"), d), -4.0);
  // RMS of t over t = 0, 0.25, ..., 1: sqrt((0 + 1/16 + 1/4 + 9/16 + 1) / 5).
  EXPECT_EQ(One(Metric("f", Kind::kRms, "src.y[0]", "", 0.0, 1.0), d), std::sqrt(1.875 / 5));
  // "final" is the last sample in the window: t = 1 for [0, 1.1].
  EXPECT_EQ(One(Metric("g", Kind::kFinal, "src.y[0]", "", 0.0, 1.1), d), 1.0);
  // The window's ends are included: [0.5, 0.5] holds one sample.
  EXPECT_EQ(One(Metric("h", Kind::kMax, "src.y[1]", "", 0.5, 0.5), d), -1.0);
}

TEST(Metrics, DifferencesAndComponents) {
  const LoggedData d = Ramps();
  // t - (-2 t) = 3 t, largest at t = 2.
  EXPECT_EQ(One(Metric("e3", Kind::kMaxAbs, "src.y[0]", "src.y[1]"), d), 6.0);
  // t - 1 over [0, 2]: |t - 1| <= 1, RMS sqrt(sum (k/4 - 1)^2 / 9) = sqrt(3.75 / 9).
  EXPECT_EQ(One(Metric("m", Kind::kMaxAbs, "src.y[0]", "ref.y"), d), 1.0);
  EXPECT_EQ(One(Metric("r", Kind::kRms, "src.y[0]", "ref.y[0]"), d), std::sqrt(3.75 / 9));
  // One value per component, named by the port's entry.
  const std::vector<MetricValue> each = EvaluateMetric(Metric("lo", Kind::kMin, "src.y", "", 1.0, 2.0, true), d);
  ASSERT_EQ(each.size(), 2u);
  EXPECT_EQ(each[0].name, "lo[0]");
  EXPECT_EQ(each[0].value, 1.0);
  EXPECT_EQ(each[1].name, "lo[1]");
  EXPECT_EQ(each[1].value, -4.0);
  const std::vector<MetricValue> entry = EvaluateMetric(Metric("z", Kind::kMax, "src.y[1]", "", -1, 9, true), d);
  ASSERT_EQ(entry.size(), 1u);
  EXPECT_EQ(entry[0].name, "z[1]");
  EXPECT_EQ(entry[0].value, 0.0);
  // All in order, end to end.
  const std::vector<MetricValue> all =
      EvaluateMetrics({Metric("a", Kind::kMax, "src.y"), Metric("lo", Kind::kMin, "src.y", "", 1.0, 2.0, true)}, d);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].name + all[1].name + all[2].name, "alo[0]lo[1]");
}

TEST(Metrics, AnEmptyWindowIsNaNWithAReason) {
  const LoggedData d = Ramps();
  const std::vector<MetricValue> v = EvaluateMetric(Metric("late", Kind::kRms, "src.y", "", 5.0, 6.0), d);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(std::isnan(v[0].value));
  EXPECT_EQ(v[0].note, "no sample in the window [5, 6] s (samples from t = 0 to 2 s)");
  const std::vector<MetricValue> each = EvaluateMetric(Metric("late", Kind::kFinal, "src.y", "", 5, 6, true), d);
  ASSERT_EQ(each.size(), 2u);
  EXPECT_TRUE(std::isnan(each[1].value));
  EXPECT_EQ(each[1].name, "late[1]");
  const std::vector<MetricValue> none = EvaluateMetric(Metric("x", Kind::kMax, "src.y"), LoggedData{{}, {{"src.y", {{}}}}});
  EXPECT_TRUE(std::isnan(none[0].value));
  EXPECT_THAT(none[0].note, HasSubstr("nothing was logged"));
}

TEST(Metrics, ANaNSampleMakesTheValueNaNAndSaysWhere) {
  LoggedData d = Ramps();
  d.signals[0].columns[1][3] = std::numeric_limits<double>::quiet_NaN();  // t = 0.75
  const std::vector<MetricValue> v = EvaluateMetric(Metric("m", Kind::kMax, "src.y"), d);
  EXPECT_TRUE(std::isnan(v[0].value));
  EXPECT_EQ(v[0].note, "m[1]: the signal is NaN at t = 0.75 s");
  EXPECT_EQ(One(Metric("m0", Kind::kMax, "src.y[0]"), d), 2.0);  // the other entry is fine
}

TEST(Metrics, WhatCannotBeEvaluatedIsAnErrorNamingTheMetric) {
  const LoggedData d = Ramps();
  auto error = [&](const MetricDescription& m) {
    try {
      EvaluateMetric(m, d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(Metric("m", Kind::kMax, "other.y")), "test.yaml:7:5: metric 'm': 'other.y' is not logged");
  EXPECT_EQ(error(Metric("m", Kind::kMax, "src.y[2]")),
            "test.yaml:7:5: metric 'm': 'src.y[2]': entry 2 of a port of size 2");
  EXPECT_THAT(error(Metric("m", Kind::kMax, "src.y[0][0]")), HasSubstr("more than one index"));
  EXPECT_EQ(error(Metric("m", Kind::kMax, "src.y", "ref.y")),
            "test.yaml:7:5: metric 'm': 'src.y' has 2 entries and 'ref.y' 1; 'minus' must have as many");
}

// A file's sources logged by the loggers BuildDiagram adds, then evaluated:
// a sine and the clock sampled at t = k / 8, every value computed here the
// way the block computes it.
TEST(Metrics, OnTheLogsOfABuiltFile) {
  const DiagramFile file = ParseDiagramFile(R"(
name: sources
blocks:
  - {name: wave, type: sine, parameters: {amplitude: 2, frequency: 3, phase: 0.5, bias: 0.25}}
  - {name: time, type: clock}
simulation: {t_final: 2}
log: {period: 0.125, ports: [wave.y, time.y]}
metrics:
  - {name: peak, kind: max, of: wave.y}
  - {name: rms, kind: rms, of: wave.y, window: [1, 2]}
  - {name: last, kind: final, of: time.y, window: [0, 1.3]}
  - {name: gap, kind: max_abs, of: wave.y, minus: time.y}
)",
                                            "sources.yaml");
  BuiltDiagram built = BuildDiagram(file);
  Simulator sim(*built.diagram, file.simulation.config);
  sim.AdvanceTo(*file.simulation.t_final);
  const LoggedData data = CollectLoggedData(built, sim.get_context());
  ASSERT_EQ(data.times.size(), 17u);
  ASSERT_EQ(data.signals.size(), 2u);
  EXPECT_EQ(data.signals[0].path, "wave.y");
  double peak = -INFINITY, sum2 = 0, gap = 0;
  int n = 0;
  for (int k = 0; k <= 16; ++k) {
    const double t = k * 0.125;
    EXPECT_EQ(data.times[k], t);
    const double y = 2 * std::sin(3 * t + 0.5) + 0.25;
    EXPECT_EQ(data.signals[0].columns[0][k], y) << "t = " << t;
    EXPECT_EQ(data.signals[1].columns[0][k], t);
    peak = std::max(peak, y);
    gap = std::max(gap, std::abs(y - t));
    if (t >= 1) sum2 += y * y, ++n;
  }
  const std::vector<MetricValue> v = EvaluateMetrics(file.metrics, data);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].value, peak);
  EXPECT_EQ(v[1].value, std::sqrt(sum2 / n));
  EXPECT_EQ(v[2].value, 1.25);
  EXPECT_EQ(v[3].value, gap);
}

}  // namespace
}  // namespace blockwork::io
