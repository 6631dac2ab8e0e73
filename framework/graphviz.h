// Graphviz (DOT) export of a System: a picture of a diagram's structure.
//
//   GraphvizOptions o;
//   o.max_depth = 2;
//   o.mark_feedthrough = true;
//   std::ofstream("diagram.dot") << GetGraphvizString(*diagram, o);
//   // then: dot -Tsvg diagram.dot -o diagram.svg
//
// What is drawn:
// - every diagram that is expanded is a cluster `subgraph cluster_<id>`
//   labelled with its name, the root diagram included;
// - every leaf (and every diagram at the depth limit) is a record node with
//   its input ports on the left, its name in the middle and its output ports
//   on the right; each port is a record field (`i<k>` / `o<k>`), so edges
//   attach to the port itself;
// - an expanded diagram's exported ports are small nodes inside its cluster
//   (inputs ranked first, outputs last); edges run from an exported input to
//   the inner ports it feeds and from the inner source to the exported output.
//   A connection to or from an expanded diagram ends on those boundary nodes;
// - edges run from output port to input port, in the order the connections
//   were made.
//
// Output is deterministic: ids come from the system paths (sanitized to
// [A-Za-z0-9_], made unique in traversal order; a path longer than 64
// characters gives a short id "s<k>" instead), never from addresses, and
// the traversal follows the builders' insertion order. The text is linear
// in the size of the diagram at any depth (bounded ids and indentation).
// The function returns text only; it never runs `dot`.
#pragma once

#include <blockwork/framework/system.h>

#include <string>

namespace blockwork {

/// GraphvizOptions::max_depth by default: every diagram nested less deeply
/// is drawn whole, deeper nesting is folded. Graphviz's `dot` (2.43) lays
/// out 100 nested clusters in 0.2 s and fails ("trouble in init_rank", then
/// a crash) from 256 on (docs/graphviz.md).
constexpr int kGraphvizDefaultMaxDepth = 100;

/// What GetGraphvizString draws.
struct GraphvizOptions {
  /// How many diagram levels are drawn expanded; -1 means all. The root is at
  /// depth 0, its children at depth 1, ...; a diagram at depth == max_depth is
  /// drawn as one record block listing its exported ports (so 0 draws the
  /// root as a single block). The default folds only nesting deeper than
  /// any hand-made diagram, which `dot` could not lay out.
  int max_depth{kGraphvizDefaultMaxDepth};
  /// Marks direct-feedthrough paths. Every record gets a note listing which
  /// inputs each output reads directly ("u -> y"), and an edge is drawn bold
  /// red when the value it carries reaches an output in the same evaluation:
  /// - an edge into an input port (of a leaf, of a collapsed diagram or of an
  ///   expanded diagram's boundary) is marked when that input is in the
  ///   feedthrough of at least one output of its system;
  /// - an edge into an exported output of a diagram is marked when that
  ///   diagram output has direct feedthrough from at least one diagram input.
  bool mark_feedthrough{false};
  /// Labels each edge with the size of the signal it carries.
  bool show_port_sizes{false};
  /// Graphviz rankdir: "LR" (default), "RL", "TB" or "BT".
  std::string rankdir{"LR"};
  /// Graph title shown above the picture; empty for none.
  std::string title;
};

/// The DOT text of `system` (a Diagram at any nesting depth, or a single leaf,
/// drawn as one node). Throws blockwork::Error for an unknown rankdir or a
/// max_depth below -1.
std::string GetGraphvizString(const System& system, const GraphvizOptions& options = {});

}  // namespace blockwork
