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
  TreeBuilder(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

  YamlNode TakeRoot() {
    if (!roots_.empty()) return std::move(roots_.front());
    return YamlNode{};
  }
  // The innermost container still open (where a syntax error is), or nullptr.
  const YamlNode* innermost_open() const { return open_.empty() ? nullptr : open_.back(); }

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
    if (tag == "!") CheckClosed(mark);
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
  // yaml-cpp (0.7) takes a quoted scalar left open to the end of the text
  // as if it were closed there, swallowing the rest of the file: refuse it.
  void CheckClosed(const YAML::Mark& mark) const {
    if (mark.pos < 0 || mark.pos >= static_cast<int>(text_.size())) return;
    const char quote = text_[static_cast<std::size_t>(mark.pos)];
    if (quote != '"' && quote != '\'') return;
    for (std::size_t i = static_cast<std::size_t>(mark.pos) + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;  // an escape: the next character is never the closing quote
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' stands for one ' inside single quotes
        } else {
          return;
        }
      }
    }
    FailAt(Where(mark), std::string("YAML syntax error: the quoted text starting here has no closing ") + quote);
  }
  void CheckAnchor(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) {
      FailAt(Where(mark), "YAML anchors (&name) are not accepted in diagram files: write the value out");
    }
  }
  // Counts a new node at `where` and checks the depth it would have.
  void Count(const SourcePosition& where) {
    if (++nodes_ > kMaxYamlNodes) {
      FailAt(where, "the document has more than " + std::to_string(kMaxYamlNodes) + " YAML nodes");
    }
    const int depth = static_cast<int>(open_.size()) + 1;
    if (depth > kMaxYamlDepth) {
      FailAt(where, "YAML nested " + std::to_string(depth) + " levels deep; diagram files allow at most " +
                        std::to_string(kMaxYamlDepth) + " (yaml-cpp's own limit is " +
                        std::to_string(kYamlCppDepthLimit) + ")");
    }
  }
  // Adds a finished node to the open container (or as the root). Nodes are
  // built in place: a container's children vector only grows while it is open.
  void Add(YamlNode n) {
    Count(n.where);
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
    Count(n.where);
    if (open_.empty()) {
      roots_.push_back(std::move(n));
      open_.push_back(&roots_.back());
    } else {
      open_.back()->items.push_back(std::move(n));
      open_.push_back(&open_.back()->items.back());
    }
  }
  void Close() { open_.pop_back(); }

  const std::string& text_;
  std::string file_;
  int documents_{0};
  long nodes_{0};
  std::vector<YamlNode> roots_;
  std::vector<YamlNode*> open_;  // the containers being filled; each points into its parent's items
};

// A yaml-cpp exception as "file:line:column: YAML syntax error: <yaml-cpp's
// words> (<what to check>)". A bracket left open to the end of the text is
// reported where it opens: yaml-cpp's mark is then only the end of the file.
[[noreturn]] void SyntaxError(const YAML::Exception& e, const YamlNode* open, const std::string& text,
                              const std::string& file) {
  SourcePosition where{file, e.mark.line + 1, e.mark.column + 1};
  const bool at_end = e.mark.pos < 0 || e.mark.pos >= static_cast<int>(text.find_last_not_of(" \t\r\n") + 1);
  std::string hint;
  auto unclosed = [&](YamlNode::Kind kind, const char* opening, const char* closing, const char* name) {
    const bool known = open && open->kind == kind;
    if (at_end && known) {
      hint = std::string("the ") + name + " opened by '" + opening + "' here is never closed by '" + closing +
             "'; the text ends at " + where.ToString();
      where = open->where;
    } else {
      hint = std::string("expected ',' or '") + closing + "' after an entry of " + (known ? "the " : "a ") + opening +
             "..." + closing + " " + name + (known ? " opened at " + open->where.ToString() : "");
    }
  };
  // yaml-cpp quotes the character it stopped at, which may be a control character.
  std::string m;
  for (const char c : e.msg) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      static const char* const kHex = "0123456789abcdef";
      m += std::string("\\x") + kHex[(c >> 4) & 0xf] + kHex[c & 0xf];
    } else {
      m += c;
    }
  }
  if (m == YAML::ErrorMsg::END_OF_MAP_FLOW) {
    unclosed(YamlNode::Kind::kMap, "{", "}", "map");
  } else if (m == YAML::ErrorMsg::END_OF_SEQ_FLOW) {
    unclosed(YamlNode::Kind::kSequence, "[", "]", "list");
  } else if (m == YAML::ErrorMsg::FLOW_END) {
    hint = "a ']' or '}' that closes no bracket open here: check the brackets";
  } else if (m == YAML::ErrorMsg::END_OF_MAP || m == YAML::ErrorMsg::END_OF_SEQ) {
    hint = "check the indentation: the entries of one map or list start in the same column";
  } else if (m == YAML::ErrorMsg::MAP_VALUE) {
    hint = "a ':' where no key can be: check the indentation, or quote a value that holds ': '";
  } else if (m == YAML::ErrorMsg::BLOCK_ENTRY) {
    hint = "a '- ' list entry where no list can be: check the indentation, in spaces: YAML refuses tabs";
  } else if (m == YAML::ErrorMsg::MAP_KEY) {
    hint = "a key where none can be: check the indentation";
  } else if (m == YAML::ErrorMsg::UNKNOWN_ANCHOR) {
    hint = "YAML aliases (*name) are not accepted in diagram files: write the value out";
  }
  FailAt(where, "YAML syntax error: " + m + (hint.empty() ? "" : " (" + hint + ")"));
}

}  // namespace

YamlNode ParseYaml(const std::string& text, const std::string& file) {
  if (static_cast<long>(text.size()) > kMaxYamlBytes) {
    throw Error(file + ": the file has " + std::to_string(text.size()) + " bytes; at most " +
                std::to_string(kMaxYamlBytes) + " are read");
  }
  std::istringstream in(text);
  TreeBuilder builder(text, file);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::DeepRecursion& e) {
    // Not reached while kMaxYamlDepth is below yaml-cpp's limit; kept for a
    // yaml-cpp that counts depth differently.
    FailAt({file, e.mark.line + 1, e.mark.column + 1},
           "YAML nested " + std::to_string(e.depth()) + " levels deep, deeper than yaml-cpp's limit of " +
               std::to_string(e.depth() - 1));
  } catch (const YAML::Exception& e) {
    SyntaxError(e, builder.innermost_open(), text, file);
  }
  return builder.TakeRoot();
}

}  // namespace blockwork::io
