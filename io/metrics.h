// Metrics of a diagram file (docs/diagram-files.md, "Metrics") evaluated on
// the signals a run logged.
//
//   LoggedData data = CollectLoggedData(built, simulator.get_context());
//   for (const MetricValue& m : EvaluateMetrics(file.metrics, data))
//     std::cout << m.name << " = " << m.value << "\n";
//
// A metric reduces a logged port (`of`, or one entry "port[i]"), or the
// difference `of - minus` sample by sample, over the samples in its window
// t_begin <= t <= t_end:
//   max, min    the largest / smallest sample;
//   max_abs     the largest |sample|;
//   rms         sqrt(mean of sample²) over the window's samples (the log has
//               one period, so this is the signal's RMS sampled at it);
//   final       the last sample in the window (the one with the largest t;
//               for a run that stopped early, the last one logged).
// With `components: max` (the default) the result is one number, the
// largest of the per-component values; with `components: each` one value
// per component, named "<metric>[i]". A window with no sample gives NaN with
// a note saying so; a NaN sample makes its component's value NaN, with a note.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/io/diagram_file.h>

#include <string>
#include <vector>

namespace blockwork::io {

/// What a run logged: the sample times, shared by every logged port (all
/// are sampled at one period), and each port's values.
struct LoggedData {
  /// One logged port.
  struct Signal {
    std::string path;                          ///< as in the file's log.ports ("plant.y")
    std::vector<std::vector<double>> columns;  ///< columns[i][k]: entry i at times[k]
    /// The number of entries (columns).
    int size() const { return static_cast<int>(columns.size()); }
  };
  std::vector<double> times;    ///< the sample times [s], in the order logged
  std::vector<Signal> signals;  ///< in the order of log.ports
  /// The signal logged for port `path` (as written in log.ports), or nullptr.
  const Signal* Find(const std::string& path) const;
};

/// The logs of `built`'s loggers in `context` (a root context of
/// built.diagram). Throws blockwork::Error naming the port if two loggers
/// disagree on the sample times (they cannot when made by BuildDiagram).
LoggedData CollectLoggedData(const BuiltDiagram& built, const Context& context);

/// One value of a metric.
struct MetricValue {
  std::string name;  ///< the metric's name, or "<name>[i]" for component i with `components: each`
  double value{0.0};  ///< NaN when the window holds no sample (or the signal is NaN there)
  std::string note;   ///< empty, or why the value is NaN
};

/// The values of `metric` on `data`: one, or one per component with
/// `components: each`. Throws blockwork::Error ("<position>: metric
/// '<name>': ...") when `of` or `minus` is not a logged port, an entry index
/// is out of range or there is more than one, or `of` and `minus` differ in
/// size.
std::vector<MetricValue> EvaluateMetric(const MetricDescription& metric, const LoggedData& data);

/// EvaluateMetric of each metric, in order, the values end to end.
std::vector<MetricValue> EvaluateMetrics(const std::vector<MetricDescription>& metrics, const LoggedData& data);

}  // namespace blockwork::io
