// The one path grammar that names a thing inside a diagram
// (docs/diagram-files.md, "Paths"):
//
//   path   := block ("/" block)* ["." member] ("[" index "]")*
//
// "/" nests (a block inside a sub-diagram), "." names a port or a parameter
// of the block, "[i]" an entry of a vector, "[i][j]" of a matrix (0-based).
// Examples: "controller/observer.eps_o", "controller/rigid_controller.gamma_r[3]",
// "robot_environment.q[1]". Names cannot contain / . [ ] (the name rule of
// framework/limits.h), so a path splits without quoting.
#pragma once

#include <string>
#include <vector>

namespace blockwork::io {

/// A parsed path.
struct Path {
  std::vector<std::string> blocks;  ///< the block names from the root, outermost first; may be empty (".x" names the root's own port)
  std::string member;               ///< the port or parameter after ".", or empty
  std::vector<long> indices;        ///< the "[i]" entries, in order

  /// The blocks joined by "/": "controller/observer".
  std::string block_path() const;
  /// The path written back in the grammar.
  std::string ToString() const;
};

/// Parses `text`; throws blockwork::Error "path '<text>': <what is wrong>"
/// (an empty name, a stray character, an index that is not a non-negative
/// integer, text after the indices) for anything else.
Path ParsePath(const std::string& text);

}  // namespace blockwork::io
