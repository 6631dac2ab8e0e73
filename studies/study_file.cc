// Reading study files: see study_file.h and docs/studies.md.
#include <blockwork/studies/study_file.h>

#include <blockwork/framework/run_directory.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/path.h>
#include <blockwork/io/yaml_read.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace blockwork::studies {

using io::FailAt;
using io::YamlNode;

std::vector<std::string> ParameterAxis::columns() const {
  if (!per_entry || size <= 1) return {path};
  std::vector<std::string> out;
  for (int i = 0; i < size; ++i) out.push_back(path + "[" + std::to_string(i) + "]");
  return out;
}

std::string to_string(ParameterAxis::Kind kind) {
  switch (kind) {
    case ParameterAxis::Kind::kValues: return "values";
    case ParameterAxis::Kind::kRange: return "range";
    case ParameterAxis::Kind::kUniform: return "uniform";
    case ParameterAxis::Kind::kNormal: return "normal";
    case ParameterAxis::Kind::kLogUniform: return "log_uniform";
    case ParameterAxis::Kind::kSeed: return "seed";
  }
  return "?";
}

std::string to_string(Sampling sampling) {
  return sampling == Sampling::kMonteCarlo ? "monte_carlo" : "latin_hypercube";
}

long CaseCount(const StudyFile& study) {
  long n = 1;
  for (const ParameterAxis& a : study.parameters)
    if (a.is_grid()) n *= static_cast<long>(a.values.size());
  return n * study.samples;
}

namespace {

// What a parameter path names in the diagram file: its block, its spec and
// the entries it has now (for a vector parameter given one number).
struct Target {
  const io::BlockDescription* block{nullptr};
  BlockParameterSpec::Kind kind{BlockParameterSpec::Kind::kNumbers};
  int size{1};  // entries: 1 for a scalar or one entry ("k[2]")
};

Target FindTarget(const io::DiagramFile& file, const std::string& path, const io::SourcePosition& where,
                  const BlockRegistry& registry) {
  const io::Path p = io::ParseAt(path, where);
  if (p.blocks.empty() || p.member.empty())
    FailAt(where, "parameter '" + path + "': expected block/path.parameter, e.g. controller/observer.eps_o");
  const io::DiagramDescription* d = &file.diagram;
  const io::BlockDescription* b = nullptr;
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    b = d->FindBlock(p.blocks[k]);
    if (!b) FailAt(where, "parameter '" + path + "': no block '" + p.blocks[k] + "' in diagram '" + d->name + "'");
    if (k + 1 < p.blocks.size()) {
      if (!b->is_diagram()) FailAt(where, "parameter '" + path + "': '" + p.blocks[k] + "' is a block, not a diagram");
      d = b->diagram.get();
    }
  }
  if (b->is_diagram()) FailAt(where, "parameter '" + path + "': '" + p.blocks.back() + "' is a diagram; it has no parameters");
  Target t;
  t.block = b;
  bool found = false;
  for (const BlockParameterSpec& spec : registry.Get(b->type).parameters) {
    if (spec.key == p.member) {
      t.kind = spec.kind;
      found = true;
    }
  }
  if (!found) FailAt(where, "parameter '" + path + "': block type '" + b->type + "' has no parameter '" + p.member + "'");
  if (p.indices.empty() && t.kind == BlockParameterSpec::Kind::kNumbers) {
    const auto it = b->numbers.find(p.member);
    if (it != b->numbers.end() && !it->second.empty()) t.size = static_cast<int>(it->second.size());
  }
  return t;
}

// The YAML value of `x` for a parameter of `size` entries: "x" or "[x, x, ...]".
std::string Broadcast(double x, int size) {
  const std::string v = io::FormatNumber(x);
  if (size <= 1) return v;
  std::string out = "[";
  for (int i = 0; i < size; ++i) out += (i ? ", " : "") + v;
  return out + "]";
}

// Two finite numbers [a, b] with a < b (and 0 < a for a log scale).
std::pair<double, double> Interval(const YamlNode& n, const std::string& what, bool positive) {
  io::Expect(n, YamlNode::Kind::kSequence, what);
  if (n.items.size() != 2) FailAt(n.where, what + " is [low, high], two numbers");
  const double a = io::FiniteNumber(n.items[0], "the low end of " + what);
  const double b = io::FiniteNumber(n.items[1], "the high end of " + what);
  if (!(a < b)) FailAt(n.where, what + ": the low end must be below the high end");
  if (positive && !(a > 0)) FailAt(n.where, what + ": the low end must be > 0 (a log scale)");
  return {a, b};
}

class StudyReader {
 public:
  explicit StudyReader(const BlockRegistry& registry) : registry_(registry) {}

  StudyFile Read(const YamlNode& root, const std::string& file) {
    io::Expect(root, YamlNode::Kind::kMap, "a study file");
    io::CheckKeys(root, {"blockwork_study", "name", "diagram", "seed", "t_final", "samples", "sampling",
                         "parameters", "metrics", "diagram_metrics", "limits"},
                  "a study file");
    StudyFile s;
    s.where = root.where;
    s.path = file.empty() || file.front() == '<' ? "" : file;
    if (const YamlNode* v = root.Find("blockwork_study")) {
      if (io::Integer(*v, "blockwork_study (the format version)", 0, 1000) != 1)
        FailAt(v->where, "this blockwork reads study format version 1, not " + v->value);
    }
    s.name = root.Find("name") ? io::ReadName(*root.Find("name"), "study")
                               : (s.path.empty() ? "study" : std::filesystem::path(s.path).stem().string());
    const YamlNode* diagram = root.Find("diagram");
    if (!diagram) FailAt(root.where, "a study file needs 'diagram': the diagram file it runs");
    s.diagram_path = io::Resolve(io::Text(*diagram, "diagram"), file);
    try {
      s.diagram = io::LoadDiagramFile(s.diagram_path, {}, registry_);
    } catch (const Error& e) {
      FailAt(diagram->where, std::string("diagram '") + s.diagram_path + "': " + e.what());
    }
    s.files_read.push_back(s.path.empty() ? file : s.path);
    s.files_read.insert(s.files_read.end(), s.diagram.files_read.begin(), s.diagram.files_read.end());
    for (const std::string& f : s.files_read)
      s.file_sha256.push_back(f.empty() || f.front() == '<' ? "" : Sha256Hex(io::ReadFile(f, diagram->where, "file")));

    if (const YamlNode* v = root.Find("seed"))
      s.seed = static_cast<std::uint64_t>(io::Integer(*v, "seed", 0, (1L << 53)));
    if (const YamlNode* v = root.Find("t_final")) {
      s.t_final = io::FiniteNumber(*v, "t_final");
      if (*s.t_final < 0) FailAt(v->where, "t_final must be >= 0 s");
    } else if (!s.diagram.simulation.t_final) {
      FailAt(root.where, "no end time: give t_final in the study or simulation.t_final in '" + s.diagram_path + "'");
    }
    if (const YamlNode* v = root.Find("sampling")) {
      const std::string m = io::Text(*v, "sampling");
      if (m == "monte_carlo") s.sampling = Sampling::kMonteCarlo;
      else if (m == "latin_hypercube") s.sampling = Sampling::kLatinHypercube;
      else FailAt(v->where, "sampling is 'monte_carlo' or 'latin_hypercube', not '" + m + "'");
    }
    const YamlNode* parameters = root.Find("parameters");
    if (!parameters) FailAt(root.where, "a study file needs 'parameters': the list of what it varies");
    io::Expect(*parameters, YamlNode::Kind::kSequence, "parameters");
    for (const YamlNode& p : parameters->items) {
      ParameterAxis axis = ReadAxis(p, s.diagram);
      for (const ParameterAxis& other : s.parameters)
        if (other.path == axis.path) FailAt(p.where, "parameter '" + axis.path + "' is varied twice");
      s.parameters.push_back(std::move(axis));
    }
    ReadSamples(root, s);
    if (const YamlNode* v = root.Find("diagram_metrics"); !v || io::Flag(*v, "diagram_metrics"))
      s.metrics = s.diagram.metrics;
    if (const YamlNode* v = root.Find("metrics")) {
      io::ReadMetrics(*v, s.metrics);
      io::CheckMetricsAreLogged(s.metrics, s.diagram.log);
    }
    if (const YamlNode* v = root.Find("limits")) ReadLimits(*v, s.limits);
    return s;
  }

 private:
  ParameterAxis ReadAxis(const YamlNode& p, const io::DiagramFile& diagram) {
    io::Expect(p, YamlNode::Kind::kMap, "a parameter");
    const std::vector<std::string> kinds{"values", "range", "uniform", "normal", "log_uniform", "seed"};
    std::vector<std::string> keys = kinds;
    keys.insert(keys.end(), {"path", "per_entry"});
    io::CheckKeys(p, keys, "a parameter");
    ParameterAxis a;
    a.where = p.where;
    const YamlNode* path = p.Find("path");
    if (!path) FailAt(p.where, "a parameter needs 'path': block/path.parameter, e.g. controller/observer.eps_o");
    a.path = io::Text(*path, "path");
    const Target target = FindTarget(diagram, a.path, path->where, registry_);
    const YamlNode* how = nullptr;
    for (const std::string& k : kinds) {
      if (const YamlNode* n = p.Find(k)) {
        if (how) FailAt(n->where, "parameter '" + a.path + "' has two ways of choosing its values; give one of " +
                                      QuoteList(kinds));
        how = n;
        a.kind = static_cast<ParameterAxis::Kind>(&k - kinds.data());
      }
    }
    if (!how) FailAt(p.where, "parameter '" + a.path + "' needs one of " + QuoteList(kinds));
    const bool numeric = target.kind == BlockParameterSpec::Kind::kNumbers;
    if (!numeric && a.kind != ParameterAxis::Kind::kValues)
      FailAt(how->where, "parameter '" + a.path + "' is a " +
                             (target.kind == BlockParameterSpec::Kind::kString ? "string" : "matrix") +
                             "; give its values as a list ('values')");
    a.size = target.size;
    if (const YamlNode* n = p.Find("per_entry")) {
      a.per_entry = io::Flag(*n, "per_entry");
      if (a.per_entry && !a.is_random())
        FailAt(n->where, "per_entry is for a random parameter (uniform, normal, log_uniform): one draw per entry");
    }
    const std::string what = "parameter '" + a.path + "'";
    switch (a.kind) {
      case ParameterAxis::Kind::kValues:
        io::Expect(*how, YamlNode::Kind::kSequence, "values of " + what);
        if (how->items.empty()) FailAt(how->where, "values of " + what + " is empty");
        CountGridPoints(static_cast<long>(how->items.size()), how->where);
        for (const YamlNode& v : how->items) {
          a.values.push_back(YamlText(v));
          Check(diagram, a.path, a.values.back(), v.where);  // a value the block rejects: now, not per case
        }
        break;
      case ParameterAxis::Kind::kRange: {
        io::Expect(*how, YamlNode::Kind::kMap, "range of " + what);
        io::CheckKeys(*how, {"from", "to", "points", "spacing"}, "a range");
        for (const char* k : {"from", "to", "points"})
          if (!how->Find(k)) FailAt(how->where, "range of " + what + " needs 'from', 'to' and 'points'");
        const double from = io::FiniteNumber(*how->Find("from"), "from");
        const double to = io::FiniteNumber(*how->Find("to"), "to");
        const long n = io::Integer(*how->Find("points"), "points", 1, kMaxStudyCases);
        CountGridPoints(n, how->where);
        bool log = false;
        if (const YamlNode* sp = how->Find("spacing")) {
          const std::string v = io::Text(*sp, "spacing");
          if (v == "log") log = true;
          else if (v != "linear") FailAt(sp->where, "spacing is 'linear' or 'log', not '" + v + "'");
        }
        a.log_spacing = log;
        if (log && !(from > 0 && to > 0)) FailAt(how->where, "a log range needs from > 0 and to > 0");
        if (n == 1 && from != to) FailAt(how->where, "a range of 1 point needs from = to");
        for (long k = 0; k < n; ++k) {
          const double f = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
          double x = log ? std::exp(std::log(from) + f * (std::log(to) - std::log(from))) : from + f * (to - from);
          if (k == 0) x = from;  // the end points exactly (exp(log(x)) need not be x)
          if (k == n - 1) x = to;
          a.values.push_back(io::FormatNumber(x));
        }
        for (double end : {from, to}) Check(diagram, a.path, Broadcast(end, a.size), how->where);  // between them, too
        break;
      }
      case ParameterAxis::Kind::kUniform:
      case ParameterAxis::Kind::kLogUniform: {
        const auto [lo, hi] = Interval(*how, to_string(a.kind) + " of " + what, a.kind == ParameterAxis::Kind::kLogUniform);
        a.a = lo;
        a.b = hi;
        Check(diagram, a.path, Broadcast(0.5 * (lo + hi), a.size), how->where);
        break;
      }
      case ParameterAxis::Kind::kNormal: {
        io::Expect(*how, YamlNode::Kind::kMap, "normal of " + what);
        io::CheckKeys(*how, {"mean", "std"}, "a normal distribution");
        if (!how->Find("mean") || !how->Find("std")) FailAt(how->where, "normal of " + what + " needs 'mean' and 'std'");
        a.a = io::FiniteNumber(*how->Find("mean"), "mean");
        a.b = io::FiniteNumber(*how->Find("std"), "std");
        if (!(a.b > 0)) FailAt(how->Find("std")->where, "std must be > 0");
        Check(diagram, a.path, Broadcast(a.a, a.size), how->where);
        break;
      }
      case ParameterAxis::Kind::kSeed:
        if (io::Text(*how, "seed") != "random")
          FailAt(how->where, "seed: random is the only form (a seed per case from the study seed and the case id)");
        if (a.size != 1) FailAt(how->where, what + " has " + std::to_string(a.size) + " entries; a seed is one integer");
        Check(diagram, a.path, "4294967295", how->where);
        break;
    }
    return a;
  }

  // A value as YAML text that SetParameter parses back to the same value.
  static std::string YamlText(const YamlNode& n) {
    switch (n.kind) {
      case YamlNode::Kind::kNull: return "~";
      case YamlNode::Kind::kScalar: return n.quoted ? JsonString(n.value) : n.value;
      case YamlNode::Kind::kSequence: {
        std::string out = "[";
        for (std::size_t i = 0; i < n.items.size(); ++i) out += (i ? ", " : "") + YamlText(n.items[i]);
        return out + "]";
      }
      case YamlNode::Kind::kMap: {
        std::string out = "{";
        for (int k = 0; k < n.map_size(); ++k)
          out += (k ? ", " : "") + YamlText(n.key(k)) + ": " + YamlText(n.value_at(k));
        return out + "}";
      }
    }
    return "";
  }

  // Sets `value` on a copy of the diagram file and builds it, so a value
  // that does not fit or that the block rejects is an error of the study
  // file, found before any case runs.
  void Check(const io::DiagramFile& diagram, const std::string& path, const std::string& value,
             const io::SourcePosition& where) {
    io::DiagramFile copy = diagram;
    io::SetParameter(copy, {path, value}, registry_, where);
    try {
      io::BuildDiagram(copy, registry_);
    } catch (const Error& e) {
      FailAt(where, "parameter '" + path + "' = " + value + ": " + e.what());
    }
  }

  static void ReadSamples(const YamlNode& root, StudyFile& s) {
    bool random = false, drawn = false;
    for (const ParameterAxis& a : s.parameters) {
      random = random || a.is_random();
      drawn = drawn || !a.is_grid();
    }
    const YamlNode* n = root.Find("samples");
    if (n) s.samples = io::Integer(*n, "samples", 1, kMaxStudyCases);
    if (drawn && !n) FailAt(root.where, "a study with random or seed parameters needs 'samples': the draws per grid point");
    if (!drawn && s.samples > 1)
      FailAt(n->where, "samples: " + n->value + " would repeat identical cases; no parameter is random or a seed");
    if (s.sampling == Sampling::kLatinHypercube && !random)
      FailAt(root.Find("sampling")->where, "a Latin hypercube needs a random parameter (uniform, normal, log_uniform)");
    long grid = 1;
    for (const ParameterAxis& a : s.parameters)
      if (a.is_grid()) grid *= static_cast<long>(a.values.size());
    if (grid > kMaxStudyCases / s.samples)
      FailAt(n ? n->where : root.where, "the study has more than " + std::to_string(kMaxStudyCases) + " cases");
  }

  // Counts an axis of n points into the grid, failing (before its values
  // are made) when the grid passes kMaxStudyCases.
  void CountGridPoints(long n, const io::SourcePosition& where) {
    if (grid_points_ > kMaxStudyCases / n)
      FailAt(where, "the grid has more than " + std::to_string(kMaxStudyCases) + " points");
    grid_points_ *= n;
  }

  static void ReadLimits(const YamlNode& n, CaseLimits& limits) {
    io::Expect(n, YamlNode::Kind::kMap, "limits");
    io::CheckKeys(n, {"max_steps", "max_rhs_evaluations", "wall_s"}, "limits");
    const long big = std::numeric_limits<long>::max() / 2;
    if (const YamlNode* v = n.Find("max_steps")) limits.max_steps = io::Integer(*v, "max_steps", 1, big);
    if (const YamlNode* v = n.Find("max_rhs_evaluations"))
      limits.max_rhs_evaluations = io::Integer(*v, "max_rhs_evaluations", 1, big);
    if (const YamlNode* v = n.Find("wall_s")) {
      limits.wall_s = io::Number(*v, "wall_s");
      if (!(limits.wall_s > 0)) FailAt(v->where, "wall_s must be > 0 s");
    }
  }

  const BlockRegistry& registry_;
  long grid_points_{1};  // the product of the grid axes read so far
};

}  // namespace

StudyFile LoadStudyFile(const std::string& path, const BlockRegistry& registry) {
  const std::string text = io::ReadFile(path, {path}, "study file");
  return StudyReader(registry).Read(io::ParseYaml(text, path), path);
}

StudyFile ParseStudyFile(const std::string& text, const std::string& name, const BlockRegistry& registry) {
  return StudyReader(registry).Read(io::ParseYaml(text, name), name);
}

}  // namespace blockwork::studies
