// The run directory of a diagram-file run (`blockwork run --out DIR`): the
// contract is docs/diagram-files.md, "Run directory". In short:
//
//   DIR/trace.csv      t,<port path>[i],... one row per logged sample
//   DIR/metrics.json   run_id, status, reason, t_reached, every metric, solver statistics, wall time
//   DIR/diagram.yaml   the file as run (--set applied, the end time used), FormatDiagramFile
//   DIR/diagram.dot    the diagram without its loggers, direct feedthrough marked
//   DIR/diagram.svg    made from diagram.dot by Graphviz's dot, when installed
//   DIR/figures/log_<k>_<port>.png, .svg   with --plot, by gnuplot, one per logged port
//   DIR/run.json       the completion marker, written last (framework/run_directory.h)
//
// Every file is written atomically. A run that failed (diverged, a solver
// failure) writes the same files and a marker whose "status" is "failed";
// a run whose files could not be written leaves no marker.
#pragma once

#include <blockwork/framework/run_directory.h>
#include <blockwork/io/run.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace blockwork::io {

/// What a run of `blockwork run` writes (for ClearRunDirectory and
/// CheckRunDirectory): the five files above in DIR and the figures
/// `figures/log_*.png` and `figures/log_*.svg`.
const RunDirectoryLayout& DiagramRunLayout();

/// The text of trace.csv: the header "t,<path>[0],<path>[1],..." (every
/// logged port's entries in log order, `path` as in log.ports), then one
/// line per sample, each number in its shortest round-trip form
/// (FormatNumber; "nan" for NaN).
std::string FormatTraceCsv(const LoggedData& data);

/// The text of metrics.json for `result`, a run of `file` with id `run_id`
/// (the keys: docs/diagram-files.md, "Run directory"). Numbers in their
/// shortest round-trip form; NaN and infinities as null.
std::string FormatMetricsJson(const DiagramFile& file, const RunResult& result, const std::string& run_id);

/// The DOT text of the file's diagram as `blockwork graph` and diagram.dot
/// show it: built without the loggers of its log section, direct
/// feedthrough marked (GraphvizOptions::mark_feedthrough), titled with the
/// diagram's name. Throws what BuildDiagram throws.
std::string DiagramGraphviz(const DiagramFile& file, const BlockRegistry& registry = StandardBlockRegistry());

/// How WriteRunDirectory writes.
struct RunDirectoryOptions {
  std::string run_id;               ///< the run's id; NewRunId() when empty
  std::string program{"blockwork"};  ///< the marker's "program"
  bool plot{false};                 ///< draw figures/ with gnuplot (skipped with a note when it is not installed)
  /// Where notes go ("dot not found: no diagram.svg", gnuplot's failures);
  /// nullptr: nowhere.
  std::ostream* notes{nullptr};
};

/// Writes `result`, a run of `file` (as run: `--set` applied and the end
/// time that was used), into `dir`: creates the folder, clears the previous
/// run (ClearRunDirectory with DiagramRunLayout), writes each file
/// atomically and the marker last, with the run's status. Returns the files
/// written, relative to `dir`, the marker last. Throws blockwork::Error when
/// a file cannot be written; there is then no marker.
std::vector<std::string> WriteRunDirectory(const std::string& dir, const DiagramFile& file, const RunResult& result,
                                           const RunDirectoryOptions& options = {},
                                           const BlockRegistry& registry = StandardBlockRegistry());

}  // namespace blockwork::io
