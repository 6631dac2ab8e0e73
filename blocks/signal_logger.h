// SignalLogger: records its input over time, for plots and CSV files.
//
//   input ports:  u (size n)
//   output ports: none
//   state:        abstract SignalLog (in the context, so the block stays
//                 immutable and each context/run has its own log)
//   parameters:   mode (fixed): per step, or at a fixed rate (period > 0,
//                 offset >= 0)
//   behaviour:    per step:   a per-step publish appends (t, u(t)) at the
//                             initial time and after every integrator step
//                             (and event); one time may appear twice
//                             around a discrete jump.
//                 fixed rate: a periodic publish appends (t_k, u(t_k)) at
//                             exactly t_k = offset + k*period, k = 0, 1, ...
//                             (the simulator computes t_k by multiplication,
//                             so there is no drift over long runs).
//   throws:       size <= 0, period <= 0, offset < 0
//
// SignalLog stores times as a std::vector<double> and values as one column
// per sample: values() is an n x num_samples() matrix and sample_times() a
// vector (views, valid until the log grows). LogVectorOutput(port, builder,
// period) adds and wires a logger in one line. WriteCsv writes "time,<names>" then one row per sample,
// atomically (a temporary file in the same folder, then rename), and throws
// blockwork::Error naming the path if the folder cannot be written.
#pragma once

#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>

#include <string>
#include <vector>

namespace blockwork {

/// A recorded signal: sample times and one value column per sample (see above).
class SignalLog {
 public:
  /// An empty log of samples with `size` entries each.
  explicit SignalLog(int size = 0) : size_(size) {}

  /// Entries per sample.
  int size() const { return size_; }
  /// The number of samples appended since construction or the last Clear.
  int num_samples() const { return static_cast<int>(times_.size()); }
  /// True when no sample is recorded.
  bool empty() const { return times_.empty(); }
  /// The sample times, in the order appended.
  const std::vector<double>& times() const { return times_; }
  /// times() as an Eigen vector (a view, valid until the log grows).
  Eigen::Map<const Vector> sample_times() const {
    return Eigen::Map<const Vector>(times_.data(), num_samples());
  }
  /// size() x num_samples(), column k is the value at times()[k].
  Eigen::Map<const Matrix> values() const {
    return Eigen::Map<const Matrix>(data_.data(), size_, num_samples());
  }
  /// The value at times()[k], 0 <= k < num_samples() (not range-checked); a
  /// view, valid until the log grows.
  ConstVectorMap value(int k) const { return ConstVectorMap(data_.data() + k * size_, size_); }

  /// Appends the sample (t, value); throws blockwork::Error if value.size() != size().
  void Append(double t, const Eigen::Ref<const Vector>& value);
  /// Removes every sample (the size stays).
  void Clear();
  /// Reserves storage for `num_samples` samples, so appending that many does not reallocate.
  void Reserve(int num_samples);

  /// Writes the log as CSV. `column_names`: empty (then "time,u0,u1,..."),
  /// size() names for the value columns, or size() + 1 names including the
  /// time column's. Full double precision (17 significant digits). Throws
  /// blockwork::Error for another number of names, an empty path, or a
  /// file that cannot be written (naming the path).
  void WriteCsv(const std::string& path, const std::vector<std::string>& column_names = {}) const;

 private:
  int size_;
  std::vector<double> times_;
  std::vector<double> data_;  // column-major, size_ per sample
};

/// Records u over time into a SignalLog held in the context (behaviour above).
class SignalLogger final : public LeafSystem {
 public:
  /// Logs after every integrator step (per-step publish). Throws
  /// blockwork::Error for size <= 0.
  explicit SignalLogger(int size, std::string name = "logger");
  /// Logs at t = offset + k * period exactly. Throws for size <= 0,
  /// period <= 0 or not finite, or offset < 0.
  SignalLogger(int size, double period, double offset = 0.0, std::string name = "logger");

  /// The logged input u (size n).
  InputPortIndex u() const { return u_; }
  /// The input size n, the entries of each sample.
  int size() const { return size_; }
  /// True when logging after every step, false at a fixed rate.
  bool per_step() const { return period_ == 0.0; }
  /// The log period [s]; 0 for per step.
  double period() const { return period_; }
  /// The first log time of the fixed rate [s]; 0 for per step.
  double offset() const { return offset_; }

  /// The log in `context`: this logger's own context or a root context of a
  /// diagram containing it. Throws blockwork::Error if the logger is not part of it.
  const SignalLog& GetLog(const Context& context) const;
  /// Writable GetLog (to Clear the log between runs, say), with the same lookup and error.
  SignalLog& GetMutableLog(Context& context) const;

 private:
  void Init();

  int size_;
  double period_, offset_;
  InputPortIndex u_;
  AbstractStateIndex log_;
};

/// Adds a SignalLogger of `port`'s size to `builder` and connects `port` to
/// it (Drake's LogVectorOutput): per step for period 0, else at t = k *
/// period. The logger is named "<system>_<port>_log" ("_log2", "_log3", ...
/// when that name is taken). Returns the logger, owned by the builder; read
/// its data with GetLog(root_context).values() / sample_times(). Throws
/// blockwork::Error, before adding anything, if `port`'s system is not in
/// `builder` or the period is negative or not finite; a built builder throws
/// as in AddSystem.
SignalLogger* LogVectorOutput(const OutputPort& port, DiagramBuilder& builder, double period = 0.0);

}  // namespace blockwork
