// YamlTree: see yaml_tree.h.
#include <blockwork/io/yaml_tree.h>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <set>
#include <sstream>

namespace blockwork::io {

std::string SourcePosition::ToString() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void FailAt(const SourcePosition& where, const std::string& what) {
  throw Error(where.ToString() + ": " + what);
}

const YamlNode* YamlNode::Find(const std::string& name) const {
  if (!is_map()) return nullptr;
  for (int k = 0; k < map_size(); ++k) {
    if (key(k).is_scalar() && key(k).value == name) return &value_at(k);
  }
  return nullptr;
}

std::string YamlNode::Describe() const {
  switch (kind) {
    case Kind::kNull: return "nothing";
    case Kind::kScalar: return "'" + (value.size() > 40 ? value.substr(0, 40) + "..." : value) + "'";
    case Kind::kSequence: return "a list";
    case Kind::kMap: return "a map";
  }
  return "?";
}

namespace {

class TreeBuilder final : public YAML::EventHandler {
 public:
  explicit TreeBuilder(std::string file) : file_(std::move(file)) {}

  YamlNode TakeRoot() {
    if (!roots_.empty()) return std::move(roots_.front());
    return YamlNode{};
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ > 0) FailAt(Where(mark), "a diagram file holds one YAML document; this is a second one");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    CheckAnchor(mark, anchor);
    YamlNode n;
    n.where = Where(mark);
    Add(std::move(n));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    FailAt(Where(mark), "YAML aliases (*name) are not accepted in diagram files: write the value out");
  }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override {
    FailAt(Where(mark), "YAML anchors (&" + name + ") are not accepted in diagram files: write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    CheckAnchor(mark, anchor);
    YamlNode n;
    n.kind = YamlNode::Kind::kScalar;
    n.value = value;
    n.quoted = tag != "?";  // "!" for a quoted scalar, the tag itself for a tagged one
    n.where = Where(mark);
    Add(std::move(n));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    CheckAnchor(mark, anchor);
    Open(mark, YamlNode::Kind::kSequence);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    CheckAnchor(mark, anchor);
    Open(mark, YamlNode::Kind::kMap);
  }
  void OnMapEnd() override {
    const YamlNode& map = *open_.back();
    std::set<std::string> keys;
    for (int k = 0; k < map.map_size(); ++k) {
      const YamlNode& key = map.key(k);
      if (!key.is_scalar()) FailAt(key.where, "a map key must be a plain name, not " + key.Describe());
      if (!keys.insert(key.value).second) FailAt(key.where, "duplicate key '" + key.value + "'");
    }
    Close();
  }

 private:
  SourcePosition Where(const YAML::Mark& mark) const { return {file_, mark.line + 1, mark.column + 1}; }
  void CheckAnchor(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) {
      FailAt(Where(mark), "YAML anchors (&name) are not accepted in diagram files: write the value out");
    }
  }
  void Count(const YAML::Mark& mark) {
    if (++nodes_ > kMaxYamlNodes) {
      FailAt(Where(mark), "the document has more than " + std::to_string(kMaxYamlNodes) + " YAML nodes");
    }
  }
  // Adds a finished node to the open container (or as the root). Nodes are
  // built in place: a container's children vector only grows while it is open.
  void Add(YamlNode n) {
    Count(YAML::Mark{});
    if (open_.empty()) {
      roots_.push_back(std::move(n));
    } else {
      open_.back()->items.push_back(std::move(n));
    }
  }
  void Open(const YAML::Mark& mark, YamlNode::Kind kind) {
    YamlNode n;
    n.kind = kind;
    n.where = Where(mark);
    Count(mark);
    if (open_.empty()) {
      roots_.push_back(std::move(n));
      open_.push_back(&roots_.back());
    } else {
      open_.back()->items.push_back(std::move(n));
      open_.push_back(&open_.back()->items.back());
    }
  }
  void Close() { open_.pop_back(); }

  std::string file_;
  int documents_{0};
  long nodes_{0};
  std::vector<YamlNode> roots_;
  std::vector<YamlNode*> open_;  // the containers being filled; each points into its parent's items
};

}  // namespace

YamlNode ParseYaml(const std::string& text, const std::string& file) {
  if (static_cast<long>(text.size()) > kMaxYamlBytes) {
    throw Error(file + ": the file has " + std::to_string(text.size()) + " bytes; at most " +
                std::to_string(kMaxYamlBytes) + " are read");
  }
  std::istringstream in(text);
  TreeBuilder builder(file);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::DeepRecursion& e) {
    FailAt({file, e.mark.line + 1, e.mark.column + 1},
           "YAML nested deeper than " + std::to_string(e.depth() - 1) +
               " levels (yaml-cpp's limit): depth " + std::to_string(e.depth()));
  } catch (const YAML::Exception& e) {
    FailAt({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
  }
  return builder.TakeRoot();
}

}  // namespace blockwork::io
