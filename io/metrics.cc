// Metrics on logged data: see metrics.h.
#include <blockwork/io/metrics.h>

#include <blockwork/io/numbers.h>
#include <blockwork/io/path.h>

#include <cmath>
#include <limits>

namespace blockwork::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The port of a path without its entry index ("plant/a.y[1]" -> "plant/a.y").
std::string PortOf(const std::string& path) {
  Path p = ParsePath(path);
  p.indices.clear();
  return p.ToString();
}

// The columns a metric reads from `of` or `minus`: the port's, or the one entry named.
struct Operand {
  std::vector<const std::vector<double>*> columns;
  std::vector<int> entries;  // the port's entry of each column (for the component names)
};

Operand Resolve(const MetricDescription& m, const std::string& text, const LoggedData& data) {
  auto fail = [&](const std::string& what) -> void {
    FailAt(m.where, "metric '" + m.name + "': " + what);
  };
  Path p;
  try {
    p = ParsePath(text);
  } catch (const Error& e) {
    fail(e.what());
  }
  if (p.indices.size() > 1) fail("'" + text + "' has more than one index; a signal is a port or one entry of it");
  const std::vector<long> index = p.indices;
  p.indices.clear();
  const std::string port = p.ToString();
  const LoggedData::Signal* signal = data.Find(port);
  if (!signal) fail("'" + port + "' is not logged");
  Operand out;
  if (index.empty()) {
    for (int i = 0; i < signal->size(); ++i) {
      out.columns.push_back(&signal->columns[i]);
      out.entries.push_back(i);
    }
  } else {
    if (index[0] >= signal->size())
      fail("'" + text + "': entry " + std::to_string(index[0]) + " of a port of size " + std::to_string(signal->size()));
    out.columns.push_back(&signal->columns[index[0]]);
    out.entries.push_back(static_cast<int>(index[0]));
  }
  return out;
}

std::string Window(const MetricDescription& m) {
  return "[" + FormatNumber(m.t_begin) + ", " + FormatNumber(m.t_end) + "] s";
}

}  // namespace

const LoggedData::Signal* LoggedData::Find(const std::string& path) const {
  for (const Signal& s : signals)  // as written in log.ports: no parsing
    if (s.path == path) return &s;
  const std::string port = PortOf(path);
  for (const Signal& s : signals)
    if (PortOf(s.path) == port) return &s;
  return nullptr;
}

LoggedData CollectLoggedData(const BuiltDiagram& built, const Context& context) {
  LoggedData data;
  for (size_t k = 0; k < built.logged.size(); ++k) {
    const LoggedPort& port = built.logged[k];
    const SignalLog& log = port.logger->GetLog(context);
    if (k == 0) {
      data.times = log.times();
    } else if (log.times() != data.times) {
      throw Error("CollectLoggedData: the log of '" + port.path + "' has other sample times than that of '" +
                  built.logged[0].path + "' (" + std::to_string(log.num_samples()) + " and " +
                  std::to_string(data.times.size()) + " samples)");
    }
    LoggedData::Signal s;
    s.path = port.path;
    s.columns.assign(log.size(), std::vector<double>(log.num_samples()));
    const auto values = log.values();
    for (int k2 = 0; k2 < log.num_samples(); ++k2)
      for (int i = 0; i < log.size(); ++i) s.columns[i][k2] = values(i, k2);
    data.signals.push_back(std::move(s));
  }
  return data;
}

std::vector<MetricValue> EvaluateMetric(const MetricDescription& m, const LoggedData& data) {
  const Operand of = Resolve(m, m.of, data);
  Operand minus;
  if (!m.minus.empty()) {
    minus = Resolve(m, m.minus, data);
    if (minus.columns.size() != of.columns.size())
      FailAt(m.where, "metric '" + m.name + "': '" + m.of + "' has " + std::to_string(of.columns.size()) +
                          " entries and '" + m.minus + "' " + std::to_string(minus.columns.size()) +
                          "; 'minus' must have as many");
  }
  // The samples in the window.
  std::vector<size_t> in;
  for (size_t k = 0; k < data.times.size(); ++k)
    if (data.times[k] >= m.t_begin && data.times[k] <= m.t_end) in.push_back(k);

  const bool each = m.components == MetricDescription::Components::kEach;
  // Named by the port's entry: "e[1]" for `of: x.y[1]` too.
  auto component = [&](size_t c) { return m.name + "[" + std::to_string(of.entries[c]) + "]"; };
  if (in.empty()) {
    const std::string note =
        "no sample in the window " + Window(m) +
        (data.times.empty() ? std::string(" (nothing was logged)")
                            : " (samples from t = " + FormatNumber(data.times.front()) + " to " +
                                  FormatNumber(data.times.back()) + " s)");
    if (!each) return {MetricValue{m.name, kNaN, note}};
    std::vector<MetricValue> out;
    for (size_t c = 0; c < of.columns.size(); ++c) out.push_back(MetricValue{component(c), kNaN, note});
    return out;
  }
  std::vector<MetricValue> per_component;
  for (size_t c = 0; c < of.columns.size(); ++c) {
    MetricValue v;
    v.name = component(c);
    double max = -std::numeric_limits<double>::infinity(), min = -max, max_abs = 0.0, sum2 = 0.0, last = 0.0;
    for (size_t k : in) {
      const double x = (*of.columns[c])[k] - (minus.columns.empty() ? 0.0 : (*minus.columns[c])[k]);
      if (std::isnan(x) && v.note.empty()) v.note = "the signal is NaN at t = " + FormatNumber(data.times[k]) + " s";
      max = std::max(max, x);
      min = std::min(min, x);
      max_abs = std::max(max_abs, std::abs(x));
      sum2 += x * x;
      last = x;
    }
    switch (m.kind) {
      case MetricDescription::Kind::kMax: v.value = max; break;
      case MetricDescription::Kind::kMin: v.value = min; break;
      case MetricDescription::Kind::kMaxAbs: v.value = max_abs; break;
      case MetricDescription::Kind::kRms: v.value = std::sqrt(sum2 / static_cast<double>(in.size())); break;
      case MetricDescription::Kind::kFinal: v.value = last; break;
    }
    if (!v.note.empty()) v.value = kNaN;  // std::max and std::min would drop a NaN
    per_component.push_back(v);
  }
  if (each) return per_component;
  MetricValue out{m.name, -std::numeric_limits<double>::infinity(), ""};
  for (size_t c = 0; c < per_component.size(); ++c) {
    if (!per_component[c].note.empty()) {
      out.value = kNaN;
      out.note = (per_component.size() > 1 ? per_component[c].name + ": " : std::string()) + per_component[c].note;
      break;
    }
    out.value = std::max(out.value, per_component[c].value);
  }
  return {out};
}

std::vector<MetricValue> EvaluateMetrics(const std::vector<MetricDescription>& metrics, const LoggedData& data) {
  std::vector<MetricValue> out;
  for (const MetricDescription& m : metrics) {
    std::vector<MetricValue> values = EvaluateMetric(m, data);
    out.insert(out.end(), values.begin(), values.end());
  }
  return out;
}

}  // namespace blockwork::io
