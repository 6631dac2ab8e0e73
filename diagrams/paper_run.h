// Running the paper's closed loop: the simulation with a divergence guard
// and progress, the 1 kHz trace (docs/model.md §10 signals, SI units) and
// the summary metrics of docs/model.md §10. Used by
// examples/paper_reproduction and by tests/diagrams.
#pragma once

#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/framework/run_directory.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace blockwork::diagrams {

/// A table: named columns, one row per sample at the trace rate.
struct Trace {
  std::vector<std::string> columns;       ///< column names (TraceColumns() for a run's trace)
  std::vector<std::vector<double>> rows;  ///< one value per column; NaN for a signal the variant lacks
  /// The index of column `name`; throws blockwork::Error listing the columns when there is none.
  int column(const std::string& name) const;
  /// True if there is a column `name`.
  bool has_column(const std::string& name) const;
  /// Full precision CSV ("nan" for signals the variant does not have),
  /// written atomically (temporary file in the same folder, then rename).
  /// Throws blockwork::Error naming the path when it cannot be written.
  void WriteCsv(const std::string& path) const;
};

/// The columns written for every variant, in this order (docs/model.md
/// §10): t, q1, q2, theta1, theta2, thetadot1, thetadot2, tau_j1, tau_j2,
/// tau_j_dot1, tau_j_dot2, x, y, x_d, y_d, F_d, f_n, f_t, x1_hat1, x1_hat2,
/// x2_hat1, x2_hat2, u1, u2, mu, mu_hat, p_hat1..p_hat5, then extras:
/// qd1, qd2, xd, yd, tau_j_meas1/2, tau_md1/2, contact.
std::vector<std::string> TraceColumns();

/// How RunClosedLoop runs: the horizon, the divergence guard, progress output.
struct RunOptions {
  double t_final{10.0};  ///< the end time [s]
  /// Divergence guard (framework/guarded_run.h): stop when a continuous
  /// state is not finite or its magnitude exceeds this; 0: no guard.
  double state_limit{1e6};
  /// Progress line on this stream (nullptr: silent), shown only once the
  /// run has taken more than a second of wall time.
  std::ostream* progress{nullptr};
  std::string label;  ///< prefix of the progress line (empty: the variant's name)
};

/// What one run did: how it ended, the solver's statistics, the wall time and the trace.
struct RunResult {
  std::string variant;    ///< the variant run (options.variant)
  bool completed{false};  ///< reached t_final
  bool diverged{false};   ///< stopped by the guard or by a solver failure
  double t_reached{0.0};  ///< the time the run ended at [s]
  /// "completed", or how the run ended early (GuardedRunOutcome::message):
  /// "diverged at t = ... s: ...", "solver failure at t = ... s: ...".
  std::string status;
  SimulatorStats stats;   ///< the simulator's statistics at the end of the run
  double wall_s{0.0};     ///< wall time of build, simulation and trace assembly [s]
  Trace trace;            ///< the trace up to t_reached; empty when options.log is false
};

/// Builds options.variant, simulates it to run.t_final and returns the trace.
/// Never throws for a failing or diverging run: the result says what happened.
/// A loop that cannot be built throws, as in BuildClosedLoop.
RunResult RunClosedLoop(const ClosedLoopOptions& options, const RunOptions& run,
                        const VariantRegistry& registry = VariantRegistry::BuiltIn());

/// max / RMS of a nonnegative error signal over the whole trace and over
/// t ∈ [1, 10] s (after the start transient; to the end of the trace if shorter).
struct ErrorStats {
  double max_all{0},  ///< max over the whole trace (NaN when not available)
      rms_all{0},     ///< RMS over the whole trace (NaN when not available)
      max_1_10{0},    ///< max over t ∈ [1, 10] s (NaN when no sample is in it)
      rms_1_10{0};    ///< RMS over t ∈ [1, 10] s (NaN when no sample is in it)
  bool available{false};  ///< false when the variant lacks the signal (such as x̂_2 in rigid_control_only)
};

/// The summary metrics of docs/model.md §10, from a trace (ComputeMetrics).
struct Metrics {
  ErrorStats x_err;        ///< |x − x_d| [m]
  ErrorStats force_err;    ///< |f_n − F_d| [N]
  ErrorStats tau_dot_err;  ///< max over joints |x̂_2 − τ̇_j| [N m/s]
  ErrorStats mu_err;       ///< |μ̂ − μ| while sliding (s > v_min) and loaded (|f_n| > f_min)
  double max_abs_u{0};     ///< max over the run of |u_i| [N m]
  /// max |u_i| for 1 ≤ t < 10 s: leaves out the start transient and the
  /// sample at T_f = 10 s, where the Ḟ_d kink (docs/model.md §4) steps τ_md
  /// and the filter's τ̈_md output jumps (|u| ~ 1e6 N m there; in max_abs_u).
  double max_abs_u_1_10{0};
};
/// The metrics of `trace`, which must have every column of TraceColumns()
/// (else throws blockwork::Error listing its columns).
Metrics ComputeMetrics(const Trace& trace);

// ---- run directories (docs/hardening.md, "Run directories") ----

/// What a run of paper_reproduction writes, for ClearRunDirectory and
/// CheckRunDirectory (framework/run_directory.h): in the run directory and
/// in `DIR/VARIANT/` for each built-in variant, trace.csv, metrics.*,
/// diagram*.dot/svg, ablations.*, and in their `figures/` the figures
/// `figNN_*` and `ablation_*` (PNG, SVG).
const RunDirectoryLayout& PaperRunLayout();

}  // namespace blockwork::diagrams
