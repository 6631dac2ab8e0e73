// Reading YAML trees: see yaml_read.h.
#include <blockwork/io/yaml_read.h>

#include <blockwork/framework/limits.h>
#include <blockwork/io/numbers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace blockwork::io {

// ---- closest names, for "did you mean" ----------------------------------------------

namespace {

// Edits from a to b: insertions, deletions, substitutions and swaps of two
// neighbours ("gian" is one edit from "gain").
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

// " (did you mean 'gain', 'gains'?)" for up to three names within a few
// edits (about one per three characters, and fewer than the name has) or
// starting with `wrong`, or "".
std::string Closest(const std::string& wrong, const std::vector<std::string>& valid) {
  if (wrong.size() > static_cast<std::size_t>(limits::kMaxNameLength)) return "";
  std::vector<std::pair<std::size_t, std::string>> near;
  const std::size_t limit = std::max<std::size_t>(1, wrong.size() / 3);
  for (const std::string& v : valid) {
    const std::size_t d = EditDistance(wrong, v);
    const bool prefix = wrong.size() >= 3 && v.compare(0, wrong.size(), wrong) == 0;
    if ((d <= limit && d < wrong.size()) || prefix) near.emplace_back(prefix ? 0 : d, v);
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  if (near.empty()) return "";
  std::vector<std::string> names;
  for (std::size_t k = 0; k < near.size() && k < 3; ++k) names.push_back(near[k].second);
  return " (did you mean " + QuoteList(names) + "?)";
}

// ---- node accessors -----------------------------------------------------------------

const YamlNode& Expect(const YamlNode& n, YamlNode::Kind kind, const std::string& what) {
  if (n.kind != kind) {
    const char* want = kind == YamlNode::Kind::kMap        ? "a map"
                       : kind == YamlNode::Kind::kSequence ? "a list"
                                                           : "a single value";
    FailAt(n.where, what + " must be " + want + ", not " + n.Describe());
  }
  return n;
}

// Checks that a map has only `allowed` keys.
void CheckKeys(const YamlNode& map, const std::vector<std::string>& allowed, const std::string& what) {
  for (int k = 0; k < map.map_size(); ++k) {
    const std::string& key = map.key(k).value;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      FailAt(map.key(k).where, "unknown key '" + key + "' in " + what + Closest(key, allowed) +
                                   "; valid keys: " + QuoteList(allowed));
    }
  }
}

std::string Text(const YamlNode& n, const std::string& what) {
  if (!n.is_scalar()) FailAt(n.where, what + " must be a single value, not " + n.Describe());
  return n.value;
}

double Number(const YamlNode& n, const std::string& what) {
  if (!n.is_scalar()) FailAt(n.where, what + " must be a number, not " + n.Describe());
  if (n.quoted) FailAt(n.where, what + " must be a number, not the text \"" + n.value + "\" (quoted or tagged values are text)");
  try {
    return ParseNumber(n.value, what);
  } catch (const Error& e) {
    FailAt(n.where, e.what());
  }
}

double FiniteNumber(const YamlNode& n, const std::string& what) {
  const double x = Number(n, what);
  if (!std::isfinite(x)) FailAt(n.where, what + " must be finite");
  return x;
}

long Integer(const YamlNode& n, const std::string& what, long lo, long hi) {
  const double x = Number(n, what);
  if (!(x == std::floor(x)) || x < static_cast<double>(lo) || x > static_cast<double>(hi)) {
    FailAt(n.where, what + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                        ", not " + n.value);
  }
  return static_cast<long>(x);
}

bool Flag(const YamlNode& n, const std::string& what) {
  const std::string v = Text(n, what);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  FailAt(n.where, what + " must be true or false, not '" + v + "'");
}

std::vector<double> Numbers(const YamlNode& n, const std::string& what) {
  if (n.is_scalar()) return {Number(n, what)};
  if (!n.is_sequence()) FailAt(n.where, what + " must be a number or a list of numbers, not " + n.Describe());
  if (static_cast<long>(n.items.size()) > limits::kMaxVectorSize) {
    FailAt(n.where, what + " has " + std::to_string(n.items.size()) + " entries; at most " +
                        std::to_string(limits::kMaxVectorSize));
  }
  std::vector<double> out;
  out.reserve(n.items.size());
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    out.push_back(Number(n.items[i], "entry [" + std::to_string(i) + "] of " + what));
  }
  return out;
}

// {rows, cols, data} -> the registry's {rows, cols, row-major data}.
std::vector<double> MatrixNumbers(const YamlNode& n, const std::string& what) {
  if (!n.is_map()) FailAt(n.where, what + " is a matrix: write {rows: R, cols: C, data: [row-major entries]}, not " + n.Describe());
  CheckKeys(n, {"rows", "cols", "data"}, what);
  for (const char* key : {"rows", "cols", "data"}) {
    if (!n.Find(key)) {
      FailAt(n.where, what + " has no '" + key + "': a matrix is written {rows: R, cols: C, data: [row-major entries]}");
    }
  }
  const YamlNode& data = *n.Find("data");
  const long r = Integer(*n.Find("rows"), "'rows' of " + what, 1, limits::kMaxVectorSize);
  const long c = Integer(*n.Find("cols"), "'cols' of " + what, 1, limits::kMaxVectorSize);
  if (r * c > limits::kMaxVectorSize) FailAt(n.where, what + " has more than " + std::to_string(limits::kMaxVectorSize) + " entries");
  std::vector<double> entries = Numbers(data, "'data' of " + what);
  if (static_cast<long>(entries.size()) != r * c) {
    FailAt(data.where, "'data' of " + what + " has " + std::to_string(entries.size()) + " entries; expected rows * cols = " +
                           std::to_string(r) + " * " + std::to_string(c) + " = " + std::to_string(r * c));
  }
  std::vector<double> out{static_cast<double>(r), static_cast<double>(c)};
  out.insert(out.end(), entries.begin(), entries.end());
  return out;
}

// ---- files ------------------------------------------------------------------------------

// `role` names the file in messages: "diagram file", "base file", "include file".
std::string ReadFile(const std::string& path, const SourcePosition& named_at, const std::string& role) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    FailAt(named_at, "cannot read " + role + " '" + path + "': " +
                         (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && static_cast<long>(size) > kMaxYamlBytes) {
    FailAt(named_at, role + " '" + path + "' has " + std::to_string(size) + " bytes; at most " +
                         std::to_string(kMaxYamlBytes) + " are read");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) FailAt(named_at, "cannot read " + role + " '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Resolve(const std::string& relative, const std::string& including_file) {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  const std::filesystem::path folder = including_file.empty() || including_file.front() == '<'
                                           ? std::filesystem::path(".")
                                           : std::filesystem::path(including_file).parent_path();
  return (folder / p).lexically_normal().string();
}

Path ParseAt(const std::string& text, const SourcePosition& where) {
  try {
    return ParsePath(text);
  } catch (const Error& e) {
    FailAt(where, e.what());
  }
}

std::string ReadName(const YamlNode& n, const std::string& kind) {
  const std::string name = Text(n, kind + " name");
  try {
    CheckName(name, kind);
  } catch (const Error& e) {
    FailAt(n.where, e.what());
  }
  return name;
}

// ---- metrics ------------------------------------------------------------------------------

namespace {

std::string SignalPath(const YamlNode& n) {
  const std::string text = Text(n, "a signal");
  const Path p = ParseAt(text, n.where);
  if (p.member.empty() || p.blocks.empty() || p.indices.size() > 1) {
    FailAt(n.where, "a signal is a logged port, optionally one entry: block/path.port or block/path.port[i]; not '" + text + "'");
  }
  return text;
}

}  // namespace

void ReadMetrics(const YamlNode& n, std::vector<MetricDescription>& metrics) {
  Expect(n, YamlNode::Kind::kSequence, "metrics");
  for (const YamlNode& m : n.items) {
    Expect(m, YamlNode::Kind::kMap, "a metric");
    CheckKeys(m, {"name", "kind", "of", "minus", "window", "components"}, "a metric");
    MetricDescription d;
    d.where = m.where;
    const YamlNode* name = m.Find("name");
    const YamlNode* kind = m.Find("kind");
    const YamlNode* of = m.Find("of");
    if (!name || !kind || !of) FailAt(m.where, "a metric needs 'name', 'kind' and 'of'");
    d.name = ReadName(*name, "metric");
    const std::string k = Text(*kind, "kind");
    const std::vector<std::string> kinds{"max", "min", "max_abs", "rms", "final"};
    if (k == "max") d.kind = MetricDescription::Kind::kMax;
    else if (k == "min") d.kind = MetricDescription::Kind::kMin;
    else if (k == "max_abs") d.kind = MetricDescription::Kind::kMaxAbs;
    else if (k == "rms") d.kind = MetricDescription::Kind::kRms;
    else if (k == "final") d.kind = MetricDescription::Kind::kFinal;
    else FailAt(kind->where, "metric kind '" + k + "' is not one of " + QuoteList(kinds) + Closest(k, kinds));
    d.of = SignalPath(*of);
    if (const YamlNode* minus = m.Find("minus")) d.minus = SignalPath(*minus);
    if (const YamlNode* w = m.Find("window")) {
      Expect(*w, YamlNode::Kind::kSequence, "window");
      if (w->items.size() != 2) FailAt(w->where, "window is [t_begin, t_end]");
      d.t_begin = Number(w->items[0], "window start");
      d.t_end = Number(w->items[1], "window end");
      if (!(d.t_begin <= d.t_end)) FailAt(w->where, "window start must not be after its end");
    }
    if (const YamlNode* c = m.Find("components")) {
      const std::string v = Text(*c, "components");
      if (v == "max") d.components = MetricDescription::Components::kMax;
      else if (v == "each") d.components = MetricDescription::Components::kEach;
      else FailAt(c->where, "components is 'max' (the max over the components) or 'each', not '" + v + "'");
    }
    auto same = std::find_if(metrics.begin(), metrics.end(), [&](const auto& x) { return x.name == d.name; });
    if (same != metrics.end()) {
      *same = d;  // a variant's metric replaces its base's of the same name
    } else {
      metrics.push_back(d);
    }
  }
}

// A metric reads logged data: its ports must be in log.ports.
void CheckMetricsAreLogged(const std::vector<MetricDescription>& metrics, const LogDescription& log) {
  for (const MetricDescription& m : metrics) {
    for (const std::string* signal : {&m.of, &m.minus}) {
      if (signal->empty()) continue;
      Path p = ParsePath(*signal);
      p.indices.clear();
      const std::string port = p.ToString();
      if (std::find(log.ports.begin(), log.ports.end(), port) == log.ports.end()) {
        FailAt(m.where, "metric '" + m.name + "' reads '" + port + "', which the log section does not log" +
                            Closest(port, log.ports));
      }
    }
  }
}

}  // namespace blockwork::io
