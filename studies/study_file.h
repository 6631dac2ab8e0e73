// Study files: a diagram file, the parameters to vary and how, the metrics
// to compute and each case's budget, as YAML (docs/studies.md specifies the
// format). Read by the diagram files' loader, so every error names
// "file:line:column".
//
//   const StudyFile study = LoadStudyFile("diagrams/paper/studies/gains.yaml");
//   const std::vector<StudyCase> cases = GenerateCases(study);   // studies/cases.h
//
// The files are parsed once per study: `diagram` holds the parsed diagram
// file, and each case is built from a copy of it with the case's settings
// (io::SetParameter), never by reading a file again.
#pragma once

#include <blockwork/io/diagram_file.h>
#include <blockwork/io/run.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace blockwork::studies {

/// One parameter of a study: a path into the diagram file (the grammar of
/// `--set`, docs/diagram-files.md "Paths") and how its values are chosen.
struct ParameterAxis {
  /// How the values are chosen.
  enum class Kind {
    kValues,      ///< a grid axis: the listed values (YAML, any parameter type)
    kRange,       ///< a grid axis: `points` numbers from `from` to `to`, linear or log spaced
    kUniform,     ///< a draw per case, uniform on [a, b]
    kNormal,      ///< a draw per case, normal with mean a and standard deviation b
    kLogUniform,  ///< a draw per case, log-uniform on [a, b] (0 < a < b)
    kSeed         ///< a noise seed per case: an integer in [0, 2^32) from (study seed, case id)
  };
  std::string path;  ///< "controller/rigid_controller.r", "robot_environment/arm.q0[1]"
  Kind kind{Kind::kValues};  ///< how the values are chosen
  /// kValues: each value's YAML text as written; kRange: the points, in
  /// their shortest exact form (io::FormatNumber).
  std::vector<std::string> values;
  double a{0.0};  ///< kUniform, kLogUniform: the lower bound; kNormal: the mean
  double b{0.0};  ///< kUniform, kLogUniform: the upper bound; kNormal: the standard deviation
  /// Entries of the parameter: 1 for a scalar, the vector's size for a
  /// vector parameter (from the diagram file). A number (a grid point or a
  /// draw) given to a vector parameter goes to every entry, unless
  /// per_entry, when each entry takes its own draw.
  int size{1};
  bool per_entry{false};  ///< a random axis of a vector parameter: one draw per entry
  /// kRange: the points are log spaced (`spacing: log`); the study's
  /// figures draw the axis on a log scale.
  bool log_spacing{false};
  io::SourcePosition where;  ///< the parameter's entry in the study file

  /// True for a grid axis (kValues, kRange).
  bool is_grid() const { return kind == Kind::kValues || kind == Kind::kRange; }
  /// True for a random axis (kUniform, kNormal, kLogUniform).
  bool is_random() const { return kind == Kind::kUniform || kind == Kind::kNormal || kind == Kind::kLogUniform; }
  /// The results.csv columns of the axis: its path, or "path[i]" for each
  /// entry of a per-entry draw.
  std::vector<std::string> columns() const;
};
/// "values", "range", "uniform", "normal", "log_uniform", "seed".
std::string to_string(ParameterAxis::Kind kind);

/// How a study's random axes are drawn.
enum class Sampling {
  kMonteCarlo,     ///< independent draws, each from (study seed, case id)
  kLatinHypercube  ///< one stratum per sample on every dimension, permuted once from the study seed
};
/// "monte_carlo", "latin_hypercube".
std::string to_string(Sampling sampling);

/// A case's budget (io::RunLimits): the deterministic bounds (steps,
/// right-hand-side evaluations) decide "too slow", the same on any machine,
/// thread or rank; the wall-clock limit is only a safety net against a case
/// that hangs. 0: no bound.
using CaseLimits = io::RunLimits;

/// A whole study file.
struct StudyFile {
  std::string name;          ///< the study's name (the file's `name:`, else the file's stem)
  std::string path;          ///< the study file ("" for text)
  std::string diagram_path;  ///< the diagram file, as resolved against the study file's folder
  io::DiagramFile diagram;   ///< the diagram file, parsed once
  std::uint64_t seed{1};     ///< the study seed: every draw and noise seed derives from it and the case id
  std::optional<double> t_final;  ///< each case's end time; else the diagram file's
  std::vector<ParameterAxis> parameters;  ///< in file order (results.csv's column order)
  long samples{1};           ///< draws per grid point (1 when there is no random or seed axis)
  Sampling sampling{Sampling::kMonteCarlo};  ///< how the random axes are drawn
  /// The metrics: the diagram file's (unless `diagram_metrics: false`),
  /// then the study's own, in the diagram files' syntax.
  std::vector<io::MetricDescription> metrics;
  CaseLimits limits;         ///< each case's budget
  /// Every file read: the study file, then the diagram file's (its bases,
  /// its includes); study.json records the SHA-256 of each and --resume
  /// refuses to go on when one changed.
  std::vector<std::string> files_read;
  /// The SHA-256 of each of files_read as it was when the study was loaded
  /// ("" for a text that is no file): what study.json records, the journal
  /// compares on --resume and the MPI ranks compare, taken once.
  std::vector<std::string> file_sha256;
  io::SourcePosition where;  ///< the study file's root map
};

/// The number of cases: the product of the grid axes' sizes, times `samples`.
long CaseCount(const StudyFile& study);

/// Reads a study file and the diagram file it names (relative to the study
/// file's folder), checks every parameter path against the diagram file
/// and every metric against its log; throws blockwork::Error
/// "file:line:column: ..." for anything wrong (docs/studies.md, "Errors").
StudyFile LoadStudyFile(const std::string& path, const BlockRegistry& registry = io::StandardBlockRegistry());
/// The same from text; `name` stands for the file in messages and the
/// diagram file's path is taken from the current folder.
StudyFile ParseStudyFile(const std::string& text, const std::string& name = "<text>",
                         const BlockRegistry& registry = io::StandardBlockRegistry());

/// The most cases one study may have (a guard against a grid that
/// multiplies out to more than a machine can hold).
inline constexpr long kMaxStudyCases = 10'000'000;

}  // namespace blockwork::studies
