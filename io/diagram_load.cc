// Reading diagram files: YAML tree -> DiagramFile, with base files,
// includes, variant edits and `set` (docs/diagram-files.md).
#include <blockwork/io/diagram_file.h>

#include <blockwork/framework/limits.h>
#include <blockwork/io/deep_stack.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/path.h>
#include <blockwork/io/yaml_read.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace blockwork::io {

// ---- BlockDescription / DiagramDescription --------------------------------------

BlockDescription::BlockDescription(const BlockDescription& o)
    : name(o.name), type(o.type), numbers(o.numbers), strings(o.strings),
      diagram(o.diagram ? std::make_unique<DiagramDescription>(*o.diagram) : nullptr), include(o.include),
      where(o.where), parameter_where(o.parameter_where) {}

BlockDescription& BlockDescription::operator=(const BlockDescription& o) {
  if (this != &o) *this = BlockDescription(o);
  return *this;
}

BlockDescription::~BlockDescription() = default;

BlockDescription* DiagramDescription::FindBlock(const std::string& block) {
  for (BlockDescription& b : blocks) {
    if (b.name == block) return &b;
  }
  return nullptr;
}

const BlockDescription* DiagramDescription::FindBlock(const std::string& block) const {
  return const_cast<DiagramDescription*>(this)->FindBlock(block);
}

std::string to_string(MetricDescription::Kind kind) {
  switch (kind) {
    case MetricDescription::Kind::kMax: return "max";
    case MetricDescription::Kind::kMin: return "min";
    case MetricDescription::Kind::kMaxAbs: return "max_abs";
    case MetricDescription::Kind::kRms: return "rms";
    case MetricDescription::Kind::kFinal: return "final";
  }
  return "?";
}

namespace {

using Kind = BlockParameterSpec::Kind;

// ---- the reader -------------------------------------------------------------------------

class Reader {
 public:
  // `in_place`: run on the caller's stack, which holds kInPlaceNesting
  // levels; deeper input throws internal::NeedsDeepStack.
  explicit Reader(const BlockRegistry& registry, bool in_place = false) : registry_(registry), in_place_(in_place) {}

  // Reads the file at `path`, named at `named_at` (the `base:` or `include:`
  // entry; the path alone for the file loaded) as a `role` ("base file", ...).
  DiagramFile ReadFile(const std::string& path, const SourcePosition& named_at, const std::string& role) {
    Enter(path, named_at, role);
    const std::string text = io::ReadFile(path, named_at, role);
    DiagramFile out = ReadRoot(ParseYaml(text, path), path);
    Leave();
    return out;
  }

  DiagramFile ReadText(const std::string& text, const std::string& file) {
    Enter(file, {file}, "diagram file");
    DiagramFile out = ReadRoot(ParseYaml(text, file), file);
    Leave();
    return out;
  }

  /// Every file read so far, in the order they were opened.
  const std::vector<std::string>& files_read() const { return files_read_; }

 private:
  // The chain of files being read (bases and includes), for cycles and
  // depth: a file may not (indirectly) include itself, and the chain is as
  // deep as the framework nests diagrams (an include chain nests that deep).
  void Enter(const std::string& file, const SourcePosition& named_at, const std::string& role) {
    std::string key = file;
    if (!file.empty() && file.front() != '<') {
      std::error_code ec;
      const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
      if (!ec) key = canonical.string();
    }
    for (const std::string& open : chain_) {
      if (open == key) {
        std::string cycle;
        for (const std::string& f : chain_names_) cycle += f + " -> ";
        FailAt(named_at, role + " '" + file + "' is already being read: the files name each other in a cycle: " +
                             cycle + file);
      }
    }
    if (in_place_ && static_cast<int>(chain_.size()) >= internal::kInPlaceNesting) throw internal::NeedsDeepStack{};
    if (static_cast<int>(chain_.size()) >= limits::kMaxDiagramDepth) {
      FailAt(named_at, role + " '" + file + "' would be file " + std::to_string(chain_.size() + 1) +
                           " of a chain of base and include files; at most " +
                           std::to_string(limits::kMaxDiagramDepth) +
                           " (limits::kMaxDiagramDepth, the framework's nesting limit)");
    }
    chain_.push_back(key);
    chain_names_.push_back(file);
    files_read_.push_back(file);
  }
  void Leave() {
    chain_.pop_back();
    chain_names_.pop_back();
  }

  DiagramFile ReadRoot(const YamlNode& root, const std::string& file) {
    if (root.is_null()) FailAt({file, 1, 1}, "the file is empty; a diagram file is a map with 'name' and 'blocks'");
    Expect(root, YamlNode::Kind::kMap, "a diagram file");
    const YamlNode* base = root.Find("base");
    DiagramFile out;
    if (base) {
      CheckKeys(root, {"blockwork", "base", "name", "remove", "disconnect", "unexport_inputs", "unexport_outputs",
                       "add", "connect", "export_inputs", "export_outputs", "repoint_outputs", "set", "simulation",
                       "log", "metrics", "remove_metrics"},
                "a variant file (one with 'base')");
      CheckVersion(root);
      const std::string base_path = Resolve(Text(*base, "base"), file);
      out = ReadFile(base_path, base->where, "base file");
      if (const YamlNode* n = root.Find("name")) out.diagram.name = Name(*n, "diagram");
      ApplyEdits(root, out.diagram);
    } else {
      CheckKeys(root, {"blockwork", "name", "blocks", "connections", "inputs", "outputs", "set", "simulation", "log",
                       "metrics"},
                "a diagram file");
      CheckVersion(root);
      out.diagram = ReadDiagram(root, file, "the diagram");
      out.simulation.where = root.where;
    }
    out.path = file;
    if (const YamlNode* n = root.Find("simulation")) ReadSimulation(*n, out.simulation);
    if (const YamlNode* n = root.Find("log")) out.log = ReadLog(*n);
    if (const YamlNode* n = root.Find("remove_metrics")) {
      Expect(*n, YamlNode::Kind::kSequence, "remove_metrics");
      for (const YamlNode& item : n->items) {
        const std::string name = Text(item, "remove_metrics");
        auto it = std::find_if(out.metrics.begin(), out.metrics.end(), [&](const auto& m) { return m.name == name; });
        if (it == out.metrics.end()) FailAt(item.where, "remove_metrics: the base declares no metric '" + name + "'");
        out.metrics.erase(it);
      }
    }
    if (const YamlNode* n = root.Find("metrics")) ReadMetrics(*n, out.metrics);
    CheckMetricsAreLogged(out.metrics, out.log);
    if (const YamlNode* n = root.Find("set")) {
      Expect(*n, YamlNode::Kind::kMap, "set");
      for (int k = 0; k < n->map_size(); ++k) SetFromNode(out, n->key(k), n->value_at(k));
    }
    return out;
  }

  void CheckVersion(const YamlNode& root) {
    if (const YamlNode* v = root.Find("blockwork")) {
      if (Integer(*v, "blockwork (the format version)", 0, 1000) != 1) {
        FailAt(v->where, "this blockwork reads format version 1, not " + v->value);
      }
    }
  }

  std::string Name(const YamlNode& n, const std::string& kind) { return ReadName(n, kind); }

  DiagramDescription ReadDiagram(const YamlNode& map, const std::string& file, const std::string& what) {
    DiagramDescription d;
    d.where = map.where;
    if (const YamlNode* n = map.Find("name")) d.name = Name(*n, "diagram");
    const YamlNode* blocks = map.Find("blocks");
    if (!blocks) FailAt(map.where, what + " has no 'blocks' list");
    Expect(*blocks, YamlNode::Kind::kSequence, "blocks");
    std::map<std::string, std::size_t> index;  // not FindBlock per block: quadratic in a file of 10,000 blocks
    for (const YamlNode& b : blocks->items) {
      BlockDescription block = ReadBlock(b, file);
      const auto [at, added] = index.emplace(block.name, d.blocks.size());
      if (!added) {
        FailAt(b.where, "duplicate block name '" + block.name + "' in " + what + " (the first is at " +
                            d.blocks[at->second].where.ToString() + "); names within one diagram must differ");
      }
      d.blocks.push_back(std::move(block));
    }
    if (const YamlNode* n = map.Find("connections")) ReadConnections(*n, d.connections);
    if (const YamlNode* n = map.Find("inputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "inputs");
      for (const YamlNode& e : n->items) AddExportedInput(d, ReadExportedInput(e), e.where);
    }
    if (const YamlNode* n = map.Find("outputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "outputs");
      for (const YamlNode& e : n->items) AddExportedOutput(d, ReadExportedOutput(e), e.where);
    }
    return d;
  }

  BlockDescription ReadBlock(const YamlNode& b, const std::string& file) {
    Expect(b, YamlNode::Kind::kMap, "a block");
    CheckKeys(b, {"name", "type", "parameters", "diagram", "include"}, "a block");
    BlockDescription block;
    block.where = b.where;
    const YamlNode* name = b.Find("name");
    if (!name) FailAt(b.where, "a block needs a 'name'");
    block.name = Name(*name, "block");
    const YamlNode* type = b.Find("type");
    const YamlNode* inline_diagram = b.Find("diagram");
    const YamlNode* include = b.Find("include");
    const int given = (type != nullptr) + (inline_diagram != nullptr) + (include != nullptr);
    if (given != 1) {
      FailAt(b.where, "block '" + block.name + "' needs exactly one of 'type', 'diagram' (inline) or 'include' (a file)");
    }
    if (type) {
      block.type = Text(*type, "a block's type");
      if (!registry_.Has(block.type)) {
        FailAt(type->where, "unknown block type '" + block.type + "'" + Closest(block.type, registry_.type_names()) +
                                "; `blockwork blocks` lists every type");
      }
      if (const YamlNode* p = b.Find("parameters")) ReadParameters(*p, block);
      CheckRequired(block);
    } else {
      if (b.Find("parameters")) FailAt(b.Find("parameters")->where, "a nested diagram takes no 'parameters'; set its blocks' by path");
      if (inline_diagram) {
        Expect(*inline_diagram, YamlNode::Kind::kMap, "diagram");
        CheckKeys(*inline_diagram, {"blocks", "connections", "inputs", "outputs"}, "an inline diagram");
        if (in_place_ && ++inline_depth_ > internal::kInPlaceNesting) throw internal::NeedsDeepStack{};
        block.diagram = std::make_unique<DiagramDescription>(ReadDiagram(*inline_diagram, file, "diagram '" + block.name + "'"));
        --inline_depth_;
      } else {
        block.include = Text(*include, "include");
        DiagramFile inner = ReadFile(Resolve(block.include, file), include->where, "include file");
        block.diagram = std::make_unique<DiagramDescription>(std::move(inner.diagram));
      }
      block.diagram->name = block.name;
    }
    return block;
  }

 public:
  // Parameters of a registered type, checked against its declaration.
  void ReadParameters(const YamlNode& p, BlockDescription& block) {
    Expect(p, YamlNode::Kind::kMap, "parameters of block '" + block.name + "'");
    for (int k = 0; k < p.map_size(); ++k) SetParameterValue(block, p.key(k).value, p.key(k).where, p.value_at(k), {});
  }

  const BlockParameterSpec& Spec(const BlockDescription& block, const std::string& key, const SourcePosition& where) {
    const BlockType& type = registry_.Get(block.type);
    std::vector<std::string> valid;
    for (const BlockParameterSpec& s : type.parameters) {
      if (s.key == key) return s;
      valid.push_back(s.key);
    }
    FailAt(where, "block '" + block.name + "' (" + block.type + ") has no parameter '" + key + "'" +
                      Closest(key, valid) + "; valid parameters: " + QuoteList(valid));
  }

  // Sets `key` of `block` to `value`, whole or (with indices) one entry.
  void SetParameterValue(BlockDescription& block, const std::string& key, const SourcePosition& key_where,
                         const YamlNode& value, const std::vector<long>& indices) {
    const BlockParameterSpec& spec = Spec(block, key, key_where);
    const std::string what = "parameter '" + key + "' of block '" + block.name + "' (" + block.type + ")";
    block.parameter_where[key] = value.where;
    if (spec.kind == Kind::kString) {
      if (!indices.empty()) FailAt(key_where, what + " is a string; it has no entries to index");
      if (!value.is_scalar()) FailAt(value.where, what + " must be a string, not " + value.Describe());
      block.strings[key] = value.value;
      return;
    }
    if (indices.empty()) {
      block.numbers[key] = spec.kind == Kind::kMatrix ? MatrixNumbers(value, what) : Numbers(value, what);
      return;
    }
    auto it = block.numbers.find(key);
    if (it == block.numbers.end()) {
      FailAt(key_where, what + " is not given in the file, so it has no entry to set; set it whole");
    }
    std::vector<double>& numbers = it->second;
    long flat = 0;
    if (spec.kind == Kind::kMatrix) {
      if (indices.size() != 2) FailAt(key_where, what + " is a matrix: index it as [row][column]");
      const long rows = static_cast<long>(numbers[0]), cols = static_cast<long>(numbers[1]);
      if (indices[0] >= rows || indices[1] >= cols) {
        FailAt(key_where, what + " has no entry [" + std::to_string(indices[0]) + "][" + std::to_string(indices[1]) +
                              "]: it is " + std::to_string(rows) + " x " + std::to_string(cols) + " (indices start at 0)");
      }
      flat = 2 + indices[0] * cols + indices[1];
    } else {
      if (indices.size() != 1) FailAt(key_where, what + " is a vector: index it as [i]");
      if (indices[0] >= static_cast<long>(numbers.size())) {
        FailAt(key_where, what + " has no entry [" + std::to_string(indices[0]) + "]: it has " +
                              std::to_string(numbers.size()) + (numbers.size() == 1 ? " entry" : " entries") +
                              " (indices start at 0)");
      }
      flat = indices[0];
    }
    numbers[flat] = Number(value, "entry " + Path{{}, "", indices}.ToString() + " of " + what);
  }

 private:
  void CheckRequired(const BlockDescription& block) {
    for (const BlockParameterSpec& s : registry_.Get(block.type).parameters) {
      const bool given = s.kind == Kind::kString ? block.strings.count(s.key) : block.numbers.count(s.key);
      if (s.required && !given) {
        FailAt(block.where, "block '" + block.name + "' (" + block.type + ") is missing parameter '" + s.key + "' (" +
                                s.description + ")");
      }
    }
  }

  // A diagram's own connections join two of its direct children.
  void ReadConnections(const YamlNode& n, std::vector<ConnectionDescription>& out) {
    Expect(n, YamlNode::Kind::kSequence, "connections");
    for (const YamlNode& c : n.items) {
      ConnectionDescription connection = ReadConnection(c);
      for (const std::string* end : {&connection.from, &connection.to}) {
        if (ParsePath(*end).blocks.size() != 1) {
          FailAt(c.where, "in connection '" + connection.from + " -> " + connection.to + "': '" + *end +
                              "' must be a port of a block of this diagram: block.port");
        }
      }
      out.push_back(std::move(connection));
    }
  }

 public:
  static ConnectionDescription ReadConnection(const YamlNode& c) {
    const std::string text = Text(c, "a connection");
    const std::size_t arrow = text.find("->");
    auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t");
      const auto e = s.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    if (arrow == std::string::npos || text.find("->", arrow + 2) != std::string::npos) {
      FailAt(c.where, "a connection is written \"block.output -> block.input\", not '" + text + "'");
    }
    ConnectionDescription out{trim(text.substr(0, arrow)), trim(text.substr(arrow + 2)), c.where};
    for (const std::string* end : {&out.from, &out.to}) {
      try {
        const Path p = ParsePath(*end);
        if (p.member.empty() || !p.indices.empty()) throw Error("path '" + *end + "' must name a port: block.port");
      } catch (const Error& e) {
        FailAt(c.where, std::string("in connection '") + text + "': " + e.what());
      }
    }
    return out;
  }

 private:
  ExportedInputDescription ReadExportedInput(const YamlNode& e) {
    Expect(e, YamlNode::Kind::kMap, "an exported input");
    CheckKeys(e, {"name", "to"}, "an exported input");
    ExportedInputDescription in;
    in.where = e.where;
    const YamlNode* to = e.Find("to");
    if (!to) FailAt(e.where, "an exported input needs 'to' (the inner input port, or a list of them)");
    if (to->is_scalar()) {
      in.to.push_back(ChildPort(*to));
    } else {
      Expect(*to, YamlNode::Kind::kSequence, "an exported input's 'to'");
      if (to->items.empty()) FailAt(to->where, "an exported input's 'to' lists no input port");
      for (const YamlNode& t : to->items) in.to.push_back(ChildPort(t));
    }
    in.name = e.Find("name") ? Name(*e.Find("name"), "exported input") : ParsePath(in.to.front()).member;
    return in;
  }

  ExportedOutputDescription ReadExportedOutput(const YamlNode& e) {
    Expect(e, YamlNode::Kind::kMap, "an exported output");
    CheckKeys(e, {"name", "from"}, "an exported output");
    ExportedOutputDescription out;
    out.where = e.where;
    const YamlNode* from = e.Find("from");
    if (!from) FailAt(e.where, "an exported output needs 'from' (the inner output port)");
    out.from = ChildPort(*from);
    out.name = e.Find("name") ? Name(*e.Find("name"), "exported output") : ParsePath(out.from).member;
    return out;
  }

  static std::string PortRef(const YamlNode& n) {
    const std::string text = Text(n, "a port");
    try {
      const Path p = ParsePath(text);
      if (p.member.empty() || !p.indices.empty()) throw Error("path '" + text + "' must name a port: block.port");
    } catch (const Error& e) {
      FailAt(n.where, e.what());
    }
    return text;
  }

  // "block.port" of a block of the diagram being read.
  static std::string ChildPort(const YamlNode& n) {
    const std::string text = PortRef(n);
    if (ParsePath(text).blocks.size() != 1) FailAt(n.where, "'" + text + "' must be a port of a block of this diagram: block.port");
    return text;
  }

  static void AddExportedInput(DiagramDescription& d, ExportedInputDescription in, const SourcePosition& where) {
    for (ExportedInputDescription& e : d.inputs) {
      if (e.name == in.name) FailAt(where, "diagram input '" + in.name + "' is exported twice");
    }
    d.inputs.push_back(std::move(in));
  }
  static void AddExportedOutput(DiagramDescription& d, ExportedOutputDescription out, const SourcePosition& where) {
    for (ExportedOutputDescription& e : d.outputs) {
      if (e.name == out.name) FailAt(where, "diagram output '" + out.name + "' is exported twice");
    }
    d.outputs.push_back(std::move(out));
  }

  // ---- variant edits ----------------------------------------------------------------

  // The diagram at `blocks` (a block path of nested diagrams; empty: root).
  static DiagramDescription& DiagramAt(DiagramDescription& root, const std::vector<std::string>& blocks,
                                       const SourcePosition& where, const std::string& path) {
    DiagramDescription* d = &root;
    for (const std::string& b : blocks) {
      BlockDescription* block = d->FindBlock(b);
      if (!block) FailAt(where, "path '" + path + "': no block '" + b + "' in diagram '" + d->name + "'" + Closest(b, BlockNames(*d)));
      if (!block->is_diagram()) FailAt(where, "path '" + path + "': block '" + b + "' is not a diagram");
      d = block->diagram.get();
    }
    return *d;
  }

 public:
  static std::vector<std::string> BlockNames(const DiagramDescription& d) {
    std::vector<std::string> names;
    for (const BlockDescription& b : d.blocks) names.push_back(b.name);
    return names;
  }

 private:
  // A full-path connection "a/b.y -> a/c.u" as (the diagram both are in, "b.y", "c.u").
  struct Located {
    DiagramDescription* diagram;
    std::string from, to;
    bool exported_input;  // "a.x -> a/c.u": diagram a's input x feeds c.u
  };
  static Located Locate(DiagramDescription& root, const ConnectionDescription& c) {
    const Path from = ParseAt(c.from, c.where), to = ParseAt(c.to, c.where);
    std::vector<std::string> to_parent(to.blocks.begin(), to.blocks.end() - (to.blocks.empty() ? 0 : 1));
    if (to.blocks.empty()) FailAt(c.where, "connection target '" + c.to + "' names no block");
    if (from.blocks == to_parent) {  // the source is the enclosing diagram's own input
      DiagramDescription& d = DiagramAt(root, to_parent, c.where, c.to);
      return {&d, from.member, to.blocks.back() + "." + to.member, true};
    }
    std::vector<std::string> from_parent(from.blocks.begin(), from.blocks.end() - (from.blocks.empty() ? 0 : 1));
    if (from.blocks.empty() || from_parent != to_parent) {
      FailAt(c.where, "connection '" + c.from + " -> " + c.to +
                          "' must join two blocks of one diagram (or a diagram's input to one of its blocks)");
    }
    DiagramDescription& d = DiagramAt(root, to_parent, c.where, c.to);
    return {&d, from.blocks.back() + "." + from.member, to.blocks.back() + "." + to.member, false};
  }

  void ApplyEdits(const YamlNode& root, DiagramDescription& d) {
    if (const YamlNode* n = root.Find("remove")) {
      Expect(*n, YamlNode::Kind::kSequence, "remove");
      for (const YamlNode& item : n->items) Remove(d, item);
    }
    if (const YamlNode* n = root.Find("disconnect")) {
      Expect(*n, YamlNode::Kind::kSequence, "disconnect");
      for (const YamlNode& item : n->items) Disconnect(d, ReadConnection(item));
    }
    if (const YamlNode* n = root.Find("unexport_inputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "unexport_inputs");
      for (const YamlNode& item : n->items) Unexport(d, item, true);
    }
    if (const YamlNode* n = root.Find("unexport_outputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "unexport_outputs");
      for (const YamlNode& item : n->items) Unexport(d, item, false);
    }
    if (const YamlNode* n = root.Find("add")) {
      Expect(*n, YamlNode::Kind::kSequence, "add");
      for (const YamlNode& item : n->items) Add(d, item);
    }
    if (const YamlNode* n = root.Find("connect")) {
      Expect(*n, YamlNode::Kind::kSequence, "connect");
      for (const YamlNode& item : n->items) Connect(d, ReadConnection(item));
    }
    if (const YamlNode* n = root.Find("export_inputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "export_inputs");
      for (const YamlNode& item : n->items) ExportInputs(d, item);
    }
    if (const YamlNode* n = root.Find("export_outputs")) {
      Expect(*n, YamlNode::Kind::kSequence, "export_outputs");
      for (const YamlNode& item : n->items) ExportOutputs(d, item);
    }
    if (const YamlNode* n = root.Find("repoint_outputs")) {
      Expect(*n, YamlNode::Kind::kMap, "repoint_outputs");
      for (int k = 0; k < n->map_size(); ++k) Repoint(d, n->key(k), n->value_at(k));
    }
  }

  // Removes a block with every connection and export that touches it (as
  // DiagramBuilder::RemoveSystem: an exported input left without targets goes too).
  static void Remove(DiagramDescription& root, const YamlNode& item) {
    const std::string text = Text(item, "remove");
    const Path p = ParseAt(text, item.where);
    if (!p.member.empty() || !p.indices.empty() || p.blocks.empty()) FailAt(item.where, "remove takes a block path, not '" + text + "'");
    DiagramDescription& d = DiagramAt(root, {p.blocks.begin(), p.blocks.end() - 1}, item.where, text);
    const std::string& name = p.blocks.back();
    auto it = std::find_if(d.blocks.begin(), d.blocks.end(), [&](const BlockDescription& b) { return b.name == name; });
    if (it == d.blocks.end()) FailAt(item.where, "remove: no block '" + name + "' in diagram '" + d.name + "'" + Closest(name, BlockNames(d)));
    d.blocks.erase(it);
    auto of = [&](const std::string& port) { return port.compare(0, name.size() + 1, name + ".") == 0; };
    d.connections.erase(std::remove_if(d.connections.begin(), d.connections.end(),
                                       [&](const ConnectionDescription& c) { return of(c.from) || of(c.to); }),
                        d.connections.end());
    for (ExportedInputDescription& e : d.inputs) e.to.erase(std::remove_if(e.to.begin(), e.to.end(), of), e.to.end());
    d.inputs.erase(std::remove_if(d.inputs.begin(), d.inputs.end(),
                                  [](const ExportedInputDescription& e) { return e.to.empty(); }),
                   d.inputs.end());
    d.outputs.erase(std::remove_if(d.outputs.begin(), d.outputs.end(),
                                   [&](const ExportedOutputDescription& e) { return of(e.from); }),
                    d.outputs.end());
  }

  static void Disconnect(DiagramDescription& root, const ConnectionDescription& c) {
    const Located l = Locate(root, c);
    if (l.exported_input) {
      for (auto e = l.diagram->inputs.begin(); e != l.diagram->inputs.end(); ++e) {
        if (e->name != l.from) continue;
        auto t = std::find(e->to.begin(), e->to.end(), l.to);
        if (t == e->to.end()) break;
        e->to.erase(t);
        if (e->to.empty()) l.diagram->inputs.erase(e);
        return;
      }
      FailAt(c.where, "disconnect: diagram input '" + c.from + "' does not feed '" + c.to + "'");
    }
    auto it = std::find_if(l.diagram->connections.begin(), l.diagram->connections.end(),
                           [&](const ConnectionDescription& x) { return x.from == l.from && x.to == l.to; });
    if (it == l.diagram->connections.end()) FailAt(c.where, "disconnect: there is no connection '" + c.from + " -> " + c.to + "'");
    l.diagram->connections.erase(it);
  }

  static void Connect(DiagramDescription& root, const ConnectionDescription& c) {
    const Located l = Locate(root, c);
    if (l.exported_input) {
      for (ExportedInputDescription& e : l.diagram->inputs) {
        if (e.name == l.from) {
          e.to.push_back(l.to);
          return;
        }
      }
      l.diagram->inputs.push_back({l.from, {l.to}, c.where});
      return;
    }
    l.diagram->connections.push_back({l.from, l.to, c.where});
  }

  static void Unexport(DiagramDescription& root, const YamlNode& item, bool input) {
    const std::string text = Text(item, input ? "unexport_inputs" : "unexport_outputs");
    const Path p = ParseAt(text, item.where);
    if (p.member.empty() || !p.indices.empty()) FailAt(item.where, "name an exported port as diagram.port (the root's as .port), not '" + text + "'");
    DiagramDescription& d = DiagramAt(root, p.blocks, item.where, text);
    if (input) {
      auto it = std::find_if(d.inputs.begin(), d.inputs.end(), [&](const auto& e) { return e.name == p.member; });
      if (it == d.inputs.end()) FailAt(item.where, "diagram '" + d.name + "' exports no input '" + p.member + "'");
      d.inputs.erase(it);
    } else {
      auto it = std::find_if(d.outputs.begin(), d.outputs.end(), [&](const auto& e) { return e.name == p.member; });
      if (it == d.outputs.end()) FailAt(item.where, "diagram '" + d.name + "' exports no output '" + p.member + "'");
      d.outputs.erase(it);
    }
  }

  // {name: diagram.port, to: [diagram/block.port, ...]}
  void ExportInputs(DiagramDescription& root, const YamlNode& item) {
    Expect(item, YamlNode::Kind::kMap, "export_inputs entry");
    CheckKeys(item, {"name", "to"}, "an export_inputs entry");
    const YamlNode* name = item.Find("name");
    const YamlNode* to = item.Find("to");
    if (!name || !to) FailAt(item.where, "an export_inputs entry needs 'name' (diagram.port) and 'to'");
    const Path p = ParseAt(Text(*name, "name"), name->where);
    DiagramDescription& d = DiagramAt(root, p.blocks, name->where, name->value);
    ExportedInputDescription in{p.member, {}, item.where};
    std::vector<const YamlNode*> targets;
    if (to->is_sequence()) {
      for (const YamlNode& t : to->items) targets.push_back(&t);
    } else {
      targets.push_back(to);
    }
    if (targets.empty()) FailAt(to->where, "an export_inputs entry's 'to' lists no input port");
    for (const YamlNode* t : targets) in.to.push_back(Relative(*t, p.blocks));
    AddExportedInput(d, std::move(in), item.where);
  }

  void ExportOutputs(DiagramDescription& root, const YamlNode& item) {
    Expect(item, YamlNode::Kind::kMap, "export_outputs entry");
    CheckKeys(item, {"name", "from"}, "an export_outputs entry");
    const YamlNode* name = item.Find("name");
    const YamlNode* from = item.Find("from");
    if (!name || !from) FailAt(item.where, "an export_outputs entry needs 'name' (diagram.port) and 'from'");
    const Path p = ParseAt(Text(*name, "name"), name->where);
    DiagramDescription& d = DiagramAt(root, p.blocks, name->where, name->value);
    AddExportedOutput(d, {p.member, Relative(*from, p.blocks), item.where}, item.where);
  }

  static void Repoint(DiagramDescription& root, const YamlNode& key, const YamlNode& value) {
    const Path p = ParseAt(key.value, key.where);
    DiagramDescription& d = DiagramAt(root, p.blocks, key.where, key.value);
    for (ExportedOutputDescription& e : d.outputs) {
      if (e.name == p.member) {
        e.from = Relative(value, p.blocks);
        e.where = value.where;
        return;
      }
    }
    FailAt(key.where, "repoint_outputs: diagram '" + d.name + "' exports no output '" + p.member + "'");
  }

  // "a/b/c.u" with diagram path {a, b} -> "c.u".
  static std::string Relative(const YamlNode& n, const std::vector<std::string>& diagram) {
    const std::string text = PortRef(n);
    const Path p = ParsePath(text);
    if (p.blocks.size() != diagram.size() + 1 || !std::equal(diagram.begin(), diagram.end(), p.blocks.begin())) {
      FailAt(n.where, "port '" + text + "' is not a port of a block directly inside '" + Path{diagram, "", {}}.block_path() + "'");
    }
    return p.blocks.back() + "." + p.member;
  }

  void Add(DiagramDescription& root, const YamlNode& item) {
    Expect(item, YamlNode::Kind::kMap, "an added block");
    const YamlNode* name = item.Find("name");
    if (!name) FailAt(item.where, "an added block needs a 'name' (its path: diagram/name)");
    const Path p = ParseAt(Text(*name, "name"), name->where);
    if (!p.member.empty() || !p.indices.empty() || p.blocks.empty()) FailAt(name->where, "an added block's name is a block path");
    DiagramDescription& d = DiagramAt(root, {p.blocks.begin(), p.blocks.end() - 1}, name->where, name->value);
    // Read it as a block named by its last path element.
    YamlNode copy = item;
    for (int k = 0; k < copy.map_size(); ++k) {
      if (copy.key(k).value == "name") copy.items[2 * k + 1].value = p.blocks.back();
    }
    BlockDescription block = ReadBlock(copy, item.where.file);
    if (d.FindBlock(block.name)) FailAt(item.where, "duplicate block name '" + block.name + "' in diagram '" + d.name + "'");
    d.blocks.push_back(std::move(block));
  }

 public:
  // `set:` and --set.
  void SetFromNode(DiagramFile& file, const YamlNode& key, const YamlNode& value) {
    const Path p = ParseAt(key.value, key.where);
    if (p.member.empty() || p.blocks.empty()) FailAt(key.where, "set: '" + key.value + "' must name a parameter: block.parameter");
    DiagramDescription& d = DiagramAt(file.diagram, {p.blocks.begin(), p.blocks.end() - 1}, key.where, key.value);
    BlockDescription* block = d.FindBlock(p.blocks.back());
    if (!block) {
      FailAt(key.where, "set: path '" + key.value + "': no block '" + p.blocks.back() + "' in diagram '" + d.name + "'" +
                            Closest(p.blocks.back(), BlockNames(d)));
    }
    if (block->is_diagram()) FailAt(key.where, "set: '" + p.blocks.back() + "' is a diagram; name one of its blocks");
    SetParameterValue(*block, p.member, key.where, value, p.indices);
  }

 private:
  void ReadSimulation(const YamlNode& n, SimulationDescription& s) {
    Expect(n, YamlNode::Kind::kMap, "simulation");
    CheckKeys(n, {"integrator", "rtol", "atol", "atol_by_path", "t_final", "state_limit", "initial_state", "max_step",
                  "initial_step", "max_steps", "max_events", "max_bdf_order", "linear_solver", "band_upper",
                  "band_lower", "max_nonlinear_iterations", "nonlinear_convergence_coefficient", "check_finite",
                  "zeno_relative_interval", "check_crossing_direction"},
              "simulation");
    s.where = n.where;
    SimulatorConfig& c = s.config;
    for (int k = 0; k < n.map_size(); ++k) {
      const std::string& key = n.key(k).value;
      const YamlNode& v = n.value_at(k);
      const std::string what = "simulation." + key;
      if (key == "integrator") {
        try {
          c.integrator = IntegratorKindFromString(Text(v, what));
        } catch (const Error& e) {
          FailAt(v.where, e.what());
        }
      } else if (key == "rtol") {
        c.rtol = FiniteNumber(v, what);
      } else if (key == "atol") {
        c.atol = FiniteNumber(v, what);
      } else if (key == "atol_by_path") {
        Expect(v, YamlNode::Kind::kMap, what);
        c.atol_by_system.clear();
        for (int j = 0; j < v.map_size(); ++j) c.atol_by_system.emplace_back(v.key(j).value, FiniteNumber(v.value_at(j), what + "." + v.key(j).value));
      } else if (key == "t_final") {
        s.t_final = FiniteNumber(v, what);
      } else if (key == "state_limit") {
        s.state_limit = Number(v, what);
        if (!(s.state_limit >= 0)) FailAt(v.where, what + " must be >= 0 (0: no guard)");
      } else if (key == "initial_state") {
        Expect(v, YamlNode::Kind::kMap, what);
        s.initial_state.clear();
        for (int j = 0; j < v.map_size(); ++j) {
          const std::vector<double> x = Numbers(v.value_at(j), what + "." + v.key(j).value);
          s.initial_state.emplace_back(v.key(j).value, Eigen::Map<const Vector>(x.data(), static_cast<Eigen::Index>(x.size())));
        }
      } else if (key == "max_step") {
        c.max_step = FiniteNumber(v, what);
      } else if (key == "initial_step") {
        c.initial_step = FiniteNumber(v, what);
      } else if (key == "max_steps") {
        c.max_steps = Integer(v, what, 1, 1L << 53);
      } else if (key == "max_events") {
        c.max_events = Integer(v, what, 1, 1L << 53);
      } else if (key == "max_bdf_order") {
        c.max_bdf_order = static_cast<int>(Integer(v, what, 1, 5));
      } else if (key == "linear_solver") {
        const std::string name = Text(v, what);
        const std::vector<std::string> valid{"dense", "banded", "klu", "auto"};
        if (name == "dense") c.linear_solver = LinearSolverKind::kDense;
        else if (name == "banded") c.linear_solver = LinearSolverKind::kBanded;
        else if (name == "klu") c.linear_solver = LinearSolverKind::kKlu;
        else if (name == "auto") c.linear_solver = LinearSolverKind::kAuto;
        else FailAt(v.where, what + " is '" + name + "'; valid: " + QuoteList(valid));
      } else if (key == "band_upper") {
        c.band_upper = static_cast<int>(Integer(v, what, -1, limits::kMaxVectorSize));
      } else if (key == "band_lower") {
        c.band_lower = static_cast<int>(Integer(v, what, -1, limits::kMaxVectorSize));
      } else if (key == "max_nonlinear_iterations") {
        c.max_nonlinear_iterations = static_cast<int>(Integer(v, what, 0, 1000000));
      } else if (key == "nonlinear_convergence_coefficient") {
        c.nonlinear_convergence_coefficient = FiniteNumber(v, what);
      } else if (key == "check_finite") {
        c.check_finite = Flag(v, what);
      } else if (key == "zeno_relative_interval") {
        c.zeno_relative_interval = FiniteNumber(v, what);
      } else if (key == "check_crossing_direction") {
        c.check_crossing_direction = Flag(v, what);
      }
    }
  }

  LogDescription ReadLog(const YamlNode& n) {
    Expect(n, YamlNode::Kind::kMap, "log");
    CheckKeys(n, {"period", "ports"}, "log");
    LogDescription log;
    log.where = n.where;
    const YamlNode* period = n.Find("period");
    const YamlNode* ports = n.Find("ports");
    if (!period || !ports) FailAt(n.where, "log needs 'period' (seconds) and 'ports' (a list of port paths)");
    log.period = FiniteNumber(*period, "log.period");
    if (!(log.period > 0)) FailAt(period->where, "log.period must be > 0");
    Expect(*ports, YamlNode::Kind::kSequence, "log.ports");
    for (const YamlNode& p : ports->items) {
      log.ports.push_back(PortPath(p, "a logged port"));
      log.port_where.push_back(p.where);
    }
    return log;
  }

  static std::string PortPath(const YamlNode& n, const std::string& what) {
    const std::string text = Text(n, what);
    const Path p = ParseAt(text, n.where);
    if (p.member.empty() || p.blocks.empty() || !p.indices.empty()) FailAt(n.where, what + " must be block/path.port, not '" + text + "'");
    return text;
  }

  const BlockRegistry& registry_;
  const bool in_place_;
  int inline_depth_{0};  // inline diagrams being read, one inside the other
  std::vector<std::string> chain_, chain_names_;
  std::vector<std::string> files_read_;
};

// Runs read(in_place) on the caller's stack, and again on the deep stack
// when the input nests deeper than that holds (a read has no side effects).
template <class Read>
void ReadInPlaceOrDeep(Read&& read) {
  try {
    read(true);
  } catch (const internal::NeedsDeepStack&) {
    internal::RunOnDeepStack([&] { read(false); });
  }
}

}  // namespace

DiagramFile LoadDiagramFile(const std::string& path, const std::vector<ParameterSetting>& settings,
                            const BlockRegistry& registry) {
  DiagramFile file;
  ReadInPlaceOrDeep([&](bool in_place) {
    Reader reader(registry, in_place);
    file = reader.ReadFile(path, {path}, "diagram file");
    file.files_read = reader.files_read();
  });
  for (const ParameterSetting& s : settings) SetParameter(file, s, registry);
  return file;
}

DiagramFile ParseDiagramFile(const std::string& text, const std::string& name, const BlockRegistry& registry) {
  DiagramFile file;
  ReadInPlaceOrDeep([&](bool in_place) {
    Reader reader(registry, in_place);
    file = reader.ReadText(text, name);
    file.files_read = reader.files_read();
  });
  return file;
}

void SetParameter(DiagramFile& file, const ParameterSetting& setting, const BlockRegistry& registry,
                  const SourcePosition& where) {
  const std::string origin = where.ToString() + " " + setting.path;
  SetParameter(file, setting.path, ParseYaml(setting.value, origin), registry, where);
}

void SetParameter(DiagramFile& file, const std::string& path, const YamlNode& value, const BlockRegistry& registry,
                  const SourcePosition& where) {
  Reader reader(registry);
  YamlNode key;
  key.kind = YamlNode::Kind::kScalar;
  key.value = path;
  key.where = where;
  reader.SetFromNode(file, key, value);
}

}  // namespace blockwork::io
