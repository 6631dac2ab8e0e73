// Diagram files: a diagram, its simulation settings, what to log and the
// metrics to compute, as YAML (docs/diagram-files.md specifies the format
// and is the contract for everything that reads or writes these files).
//
//   DiagramFile file = LoadDiagramFile("diagrams/paper/nominal.yaml", {{"controller/observer.eps_o", "0.002"}});
//   BuiltDiagram built = BuildDiagram(file);          // blocks by the registry, in file order
//   SaveDiagram(*built.diagram, "out.yaml");          // any diagram whose blocks are registered
//
// The description (DiagramDescription and its parts) is plain data: a file
// is parsed once and built as often as needed (a study rebuilds each case
// from it). Every part keeps the file position it came from, so an error
// found while building (a size mismatch, an algebraic loop, a parameter a
// block rejects) still names "file:line:column".
#pragma once

#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/simulator_config.h>
#include <blockwork/io/yaml_tree.h>

#include <map>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace blockwork::io {

struct DiagramDescription;

/// The registry diagram files use by default: the primitive blocks, the
/// block library and the robot blocks (blocks/robot/robot_block_types.h).
/// Made once, on first use (thread-safe), and never changed after; a
/// program that registers types of its own passes its own registry.
const BlockRegistry& StandardBlockRegistry();

/// One block of a diagram: a registered type with its parameters, or a
/// nested diagram (written inline or by `include:`).
struct BlockDescription {
  std::string name;            ///< the block's name in its diagram
  std::string type;            ///< the registered type; empty for a nested diagram
  ParameterMap numbers;        ///< numeric and matrix parameters, as the registry takes them
  StringParameterMap strings;  ///< string parameters
  std::unique_ptr<DiagramDescription> diagram;  ///< the nested diagram, or nullptr
  std::string include;         ///< the `include:` path as written (empty when inline)
  SourcePosition where;        ///< the block's entry
  std::map<std::string, SourcePosition> parameter_where;  ///< each parameter's value

  /// An empty description.
  BlockDescription() = default;
  /// A deep copy (the nested diagram included).
  BlockDescription(const BlockDescription& other);
  /// A deep copy (the nested diagram included).
  BlockDescription& operator=(const BlockDescription& other);
  /// Moves, the nested diagram with it.
  BlockDescription(BlockDescription&&) = default;
  /// Moves, the nested diagram with it.
  BlockDescription& operator=(BlockDescription&&) = default;
  ~BlockDescription();
  /// True for a nested diagram, false for a registered type.
  bool is_diagram() const { return diagram != nullptr; }
};

/// "a.y -> b.u" between two direct children of a diagram.
struct ConnectionDescription {
  std::string from;  ///< "block.port" of an output
  std::string to;    ///< "block.port" of an input
  SourcePosition where;  ///< the connection's entry
};

/// A diagram input feeding one or more child inputs.
struct ExportedInputDescription {
  std::string name;             ///< the diagram's input port name
  std::vector<std::string> to;  ///< "block.port" of each child input it feeds
  SourcePosition where;         ///< the export's entry
};

/// A diagram output showing one child output.
struct ExportedOutputDescription {
  std::string name;  ///< the diagram's output port name
  std::string from;  ///< "block.port" of the child output
  SourcePosition where;  ///< the export's entry
};

/// A diagram: blocks in order (file order is leaf order), connections in
/// order, exports in port order.
struct DiagramDescription {
  std::string name;                               ///< the diagram's name
  std::vector<BlockDescription> blocks;           ///< in leaf order
  std::vector<ConnectionDescription> connections; ///< between direct children, in order
  std::vector<ExportedInputDescription> inputs;   ///< the diagram's inputs, in port order
  std::vector<ExportedOutputDescription> outputs; ///< the diagram's outputs, in port order
  SourcePosition where;                           ///< the diagram's map in the file
  /// The block called `name`, or nullptr.
  BlockDescription* FindBlock(const std::string& name);
  /// The block called `name`, or nullptr.
  const BlockDescription* FindBlock(const std::string& name) const;
};

/// The `simulation:` section.
struct SimulationDescription {
  SimulatorConfig config;  ///< integrator, tolerances (atol_by_system from `atol_by_path`), limits
  std::optional<double> t_final;  ///< the end time; `blockwork run --t-final` overrides it
  /// Stop the run as diverged when a continuous state is not finite or
  /// exceeds this in magnitude; 0: no such guard.
  double state_limit{0.0};
  /// Continuous initial state by path (a leaf or sub-diagram), in file order.
  std::vector<std::pair<std::string, Vector>> initial_state;
  SourcePosition where;  ///< the `simulation:` map
};

/// The `log:` section: ports by path, sampled at one period.
struct LogDescription {
  double period{0.0};              ///< [s]; > 0 when ports are logged
  std::vector<std::string> ports;  ///< output ports by path ("robot_environment.q", "controller/observer.x1_hat")
  std::vector<SourcePosition> port_where;  ///< each port's entry
  SourcePosition where;                    ///< the `log:` map
};

/// One entry of `metrics:` (docs/diagram-files.md, "Metrics").
struct MetricDescription {
  /// What the metric computes over the window (docs/diagram-files.md, "Metrics").
  enum class Kind {
    kMax,     ///< the largest value
    kMin,     ///< the smallest value
    kMaxAbs,  ///< the largest magnitude
    kRms,     ///< the root mean square of the samples
    kFinal    ///< the last sample in the window
  };
  /// How components combine.
  enum class Components {
    kMax,  ///< one value: the max over the components' values
    kEach  ///< one value per component, named "<name>[i]"
  };
  std::string name;          ///< the metric's name (a valid name)
  Kind kind{Kind::kMaxAbs};  ///< what it computes
  std::string of;        ///< a logged port by path, optionally one entry ("robot_environment.x[0]")
  std::string minus;     ///< empty, or a logged port or entry subtracted from `of`
  double t_begin{-std::numeric_limits<double>::infinity()};  ///< window start [s]
  double t_end{std::numeric_limits<double>::infinity()};     ///< window end [s]
  Components components{Components::kMax};  ///< how components combine
  SourcePosition where;                      ///< the metric's entry
};
/// "max", "min", "max_abs", "rms", "final".
std::string to_string(MetricDescription::Kind kind);

/// A whole file: the diagram (the root), its settings, log and metrics.
struct DiagramFile {
  DiagramDescription diagram;              ///< the root diagram
  SimulationDescription simulation;        ///< the `simulation:` section
  LogDescription log;                      ///< the `log:` section
  std::vector<MetricDescription> metrics;  ///< the `metrics:` section, in order
  std::string path;                     ///< the file it was loaded from ("" for text)
  std::vector<std::string> files_read;  ///< every file read: this one, its bases, its includes
};

/// One `--set PATH=VALUE`: a parameter by path and its new value as YAML text.
struct ParameterSetting {
  std::string path;   ///< "controller/observer.eps_o", "robot_environment/arm.q0[1]"
  std::string value;  ///< YAML: "0.002", "[-1.52, 1.62]", "inf", "tanh", "{rows: 2, cols: 2, data: [..]}"
};

/// Reads `path` (base and includes resolved relative to the file that names
/// them), checks every block type and parameter against `registry`, then
/// applies `settings` in order. Throws blockwork::Error "file:line:column:
/// ..." for anything wrong (docs/diagram-files.md, "Errors").
DiagramFile LoadDiagramFile(const std::string& path, const std::vector<ParameterSetting>& settings = {},
                            const BlockRegistry& registry = StandardBlockRegistry());
/// The same from text; `name` stands for the file in messages, and relative
/// `base:` and `include:` paths are taken from the current folder.
DiagramFile ParseDiagramFile(const std::string& text, const std::string& name = "<text>",
                             const BlockRegistry& registry = StandardBlockRegistry());
/// Sets one parameter by path (ParameterSetting); throws naming the path
/// when it does not exist or the value does not fit (`where` is the
/// position reported, such as the `set:` entry; empty for a command line).
void SetParameter(DiagramFile& file, const ParameterSetting& setting, const BlockRegistry& registry,
                  const SourcePosition& where = {"--set"});
/// The same with the value already parsed (a study sets the same values on
/// many copies of a file, and parses each once).
void SetParameter(DiagramFile& file, const std::string& path, const YamlNode& value, const BlockRegistry& registry,
                  const SourcePosition& where = {"--set"});

/// One logged port of a built diagram.
struct LoggedPort {
  std::string path;              ///< as in the file: "robot_environment.q"
  int size{0};                          ///< the port's size
  const SignalLogger* logger{nullptr};  ///< the logger that samples it, inside `diagram`
};

/// A built diagram with the loggers its `log:` section added.
struct BuiltDiagram {
  std::unique_ptr<Diagram> diagram;  ///< the built root diagram
  std::vector<LoggedPort> logged;  ///< in the order of log.ports
};

/// Builds the diagram of `file` (blocks in file order, through `registry`)
/// and adds one SignalLogger per logged port, named "log_<k>", as the last
/// block of the diagram that holds the port's block. Errors name the
/// position of what caused them.
BuiltDiagram BuildDiagram(const DiagramFile& file, const BlockRegistry& registry = StandardBlockRegistry());

/// The description of a built diagram: every block's recipe
/// (BlockRegistry::Save), nested diagrams inline, connections and exports in
/// order. Throws blockwork::Error naming the first block that cannot be saved.
DiagramDescription DescribeDiagram(const Diagram& diagram, const BlockRegistry& registry = StandardBlockRegistry());

/// `file` as YAML text: every parameter explicit, nested diagrams inline,
/// numbers in their shortest exact form (ParseDiagramFile reads it back equal).
std::string FormatDiagramFile(const DiagramFile& file, const BlockRegistry& registry = StandardBlockRegistry());

/// Writes `diagram` as a file (DescribeDiagram, FormatDiagramFile, written
/// atomically) with default simulation settings and no log or metrics.
void SaveDiagram(const Diagram& diagram, const std::string& path,
                 const BlockRegistry& registry = StandardBlockRegistry());
/// Writes `file` (FormatDiagramFile) atomically.
void SaveDiagramFile(const DiagramFile& file, const std::string& path,
                     const BlockRegistry& registry = StandardBlockRegistry());

}  // namespace blockwork::io
