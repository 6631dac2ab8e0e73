// YamlTree: a YAML document read with yaml-cpp's event parser into a plain
// tree whose every node knows its file, line and column.
//
// Why not YAML::Node: a node there cannot tell a quoted "1" from a plain 1,
// hides aliases (an alias bomb expands into billions of nodes as soon as it
// is walked) and duplicate keys. Here aliases and anchors are refused with
// their position, a duplicate key is an error, the node count and depth are
// capped (kMaxYamlNodes, kMaxYamlDepth) and every yaml-cpp exception becomes
// a blockwork::Error "file:line:column: ...". Internal to io/.
#pragma once

#include <blockwork/framework/types.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace blockwork::io {

/// Where something is in a file: 1-based line and column ("file:3:7").
struct SourcePosition {
  std::string file;  ///< the file as named to the loader ("<text>" for a string)
  int line{0};       ///< 1-based; 0: unknown
  int column{0};     ///< 1-based
  /// "file:line:column", or the file alone when the line is unknown.
  std::string ToString() const;
};

/// Nodes one document may have (scalars, sequences and maps counted).
inline constexpr long kMaxYamlNodes = 2'000'000;
/// Bytes one diagram file may have.
inline constexpr long kMaxYamlBytes = 64L << 20;
/// Nesting yaml-cpp itself refuses (YAML::DeepRecursion at this depth, since
/// 0.7; older versions recurse without a limit).
inline constexpr int kYamlCppDepthLimit = 500;
/// Levels of YAML nesting one document may have (the root is level 1; a
/// map's keys and values are one level below it). Checked on each node as
/// it is read, below yaml-cpp's limit, so the node too deep is named at its
/// own position and no yaml-cpp recursion goes deeper than this.
inline constexpr int kMaxYamlDepth = 400;

/// One node of a YAML document.
struct YamlNode {
  /// What the node is.
  enum class Kind {
    kNull,      ///< nothing (`~`, or an empty value)
    kScalar,    ///< a single value
    kSequence,  ///< a list
    kMap        ///< a map
  };
  Kind kind{Kind::kNull};  ///< what the node is
  std::string value;   ///< a scalar's text
  bool quoted{false};  ///< a scalar written in quotes (or with a tag): text, never a number
  SourcePosition where;  ///< where the node starts
  std::vector<YamlNode> items;  ///< a sequence's items; a map's keys and values, alternating

  /// True for a null node.
  bool is_null() const { return kind == Kind::kNull; }
  /// True for a scalar.
  bool is_scalar() const { return kind == Kind::kScalar; }
  /// True for a list.
  bool is_sequence() const { return kind == Kind::kSequence; }
  /// True for a map.
  bool is_map() const { return kind == Kind::kMap; }
  /// A map's number of entries.
  int map_size() const { return static_cast<int>(items.size() / 2); }
  /// A map's k-th key.
  const YamlNode& key(int k) const { return items[2 * k]; }
  /// A map's k-th value.
  const YamlNode& value_at(int k) const { return items[2 * k + 1]; }
  /// A map's value for a scalar key `name`, or nullptr.
  const YamlNode* Find(const std::string& name) const;
  /// "a map", "a list", "a scalar 'x'", "nothing" for messages.
  std::string Describe() const;
};

/// Parses one YAML document (an empty text gives a null node). Throws
/// blockwork::Error "file:line:column: ..." for a syntax error, an alias or
/// anchor, a duplicate map key, a non-scalar map key, more than one
/// document, nesting deeper than kMaxYamlDepth, or more than kMaxYamlNodes nodes.
YamlNode ParseYaml(const std::string& text, const std::string& file);

/// Throws blockwork::Error("<where>: <what>").
[[noreturn]] void FailAt(const SourcePosition& where, const std::string& what);

}  // namespace blockwork::io
