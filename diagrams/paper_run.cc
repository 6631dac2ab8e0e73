#include <blockwork/diagrams/paper_run.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/guarded_run.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>

namespace blockwork::diagrams {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// ---- Trace ------------------------------------------------------------------------

int Trace::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  throw Error("Trace: no column '" + name + "'; columns: " + QuoteList(columns));
}

bool Trace::has_column(const std::string& name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

void Trace::WriteCsv(const std::string& path) const {
  std::string s;
  for (size_t i = 0; i < columns.size(); ++i) s += (i ? "," : "") + columns[i];
  s += '\n';
  // Each number as printf's %.17g (round trip), written by std::to_chars:
  // the same text as an ostream at precision 17, without its locale and
  // stream machinery (the cost: docs/performance.md, "CSV output").
  char buf[32];
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) s += ',';
      if (std::isnan(row[i])) {
        s += "nan";
      } else {
        const auto r = std::to_chars(buf, buf + sizeof buf, row[i], std::chars_format::general, 17);
        s.append(buf, r.ptr);
      }
    }
    s += '\n';
  }
  WriteFileAtomically(path, s, "Trace::WriteCsv");
}

std::vector<std::string> TraceColumns() {
  return {"t",        "q1",       "q2",       "theta1",   "theta2",   "thetadot1", "thetadot2",
          "tau_j1",   "tau_j2",   "tau_j_dot1", "tau_j_dot2", "x",     "y",         "x_d",
          "y_d",      "F_d",      "f_n",      "f_t",      "x1_hat1",  "x1_hat2",   "x2_hat1",
          "x2_hat2",  "u1",       "u2",       "mu",       "mu_hat",   "p_hat1",    "p_hat2",
          "p_hat3",   "p_hat4",   "p_hat5",   "qd1",      "qd2",      "xd",        "yd",
          "tau_j_meas1", "tau_j_meas2", "tau_md1", "tau_md2", "contact"};
}

// ---- run -----------------------------------------------------------------------------

namespace {

// The column layout: for each trace column, (signal name, entry) or a derived value.
struct ColumnSource {
  std::string signal;  // logged signal name (t and tau_j_dot are not logged)
  int entry{0};
};

Trace AssembleTrace(const ClosedLoop& loop, const SignalLog& log) {
  Trace trace;
  trace.columns = TraceColumns();
  const std::map<std::string, ColumnSource> sources = {
      {"q1", {"q", 0}},           {"q2", {"q", 1}},           {"theta1", {"theta", 0}},
      {"theta2", {"theta", 1}},   {"thetadot1", {"thetad", 0}}, {"thetadot2", {"thetad", 1}},
      {"tau_j1", {"tau_j", 0}},   {"tau_j2", {"tau_j", 1}},   {"x", {"x", 0}},
      {"y", {"x", 1}},            {"x_d", {"x_d", 0}},        {"y_d", {"x_d", 1}},
      {"F_d", {"F_d", 0}},        {"f_n", {"F_n", 1}},        {"f_t", {"F_t", 0}},
      {"x1_hat1", {"x1_hat", 0}}, {"x1_hat2", {"x1_hat", 1}}, {"x2_hat1", {"x2_hat", 0}},
      {"x2_hat2", {"x2_hat", 1}}, {"u1", {"u", 0}},           {"u2", {"u", 1}},
      {"mu", {"mu", 0}},          {"mu_hat", {"mu_hat", 0}},  {"qd1", {"qd", 0}},
      {"qd2", {"qd", 1}},         {"xd", {"xd", 0}},          {"yd", {"xd", 1}},
      {"tau_j_meas1", {"tau_j_meas", 0}}, {"tau_j_meas2", {"tau_j_meas", 1}},
      {"tau_md1", {"tau_md", 0}}, {"tau_md2", {"tau_md", 1}}, {"contact", {"contact", 0}},
      {"p_hat1", {"p_hat", 0}},   {"p_hat2", {"p_hat", 1}},   {"p_hat3", {"p_hat", 2}},
      {"p_hat4", {"p_hat", 3}},   {"p_hat5", {"p_hat", 4}}};
  std::map<std::string, int> offset;
  for (const TraceSignal& s : loop.trace_signals) offset[s.name] = s.offset;
  // Per column: offset in the logged vector, or -1 (not logged / derived).
  std::vector<int> index(trace.columns.size(), -1);
  for (size_t i = 0; i < trace.columns.size(); ++i) {
    auto it = sources.find(trace.columns[i]);
    if (it == sources.end()) continue;
    auto o = offset.find(it->second.signal);
    if (o != offset.end()) index[i] = o->second + it->second.entry;
  }
  const int c_t = trace.column("t");
  const int c_td1 = trace.column("tau_j_dot1"), c_td2 = trace.column("tau_j_dot2");
  const int c_th1 = trace.column("thetadot1"), c_th2 = trace.column("thetadot2");
  const int c_qd1 = trace.column("qd1"), c_qd2 = trace.column("qd2");
  const robot::Vec2 Kj = loop.options.arm.Kj;

  trace.rows.reserve(log.num_samples());
  for (int k = 0; k < log.num_samples(); ++k) {
    const double t = log.times()[k];
    const auto v = log.value(k);
    std::vector<double> row(trace.columns.size(), kNaN);
    row[c_t] = t;
    for (size_t i = 0; i < index.size(); ++i)
      if (index[i] >= 0) row[i] = v(index[i]);
    // True τ̇_j = K_j (θ̇ − q̇), from the plant state (docs/model.md §10).
    row[c_td1] = Kj(0) * (row[c_th1] - row[c_qd1]);
    row[c_td2] = Kj(1) * (row[c_th2] - row[c_qd2]);
    trace.rows.push_back(std::move(row));
  }
  return trace;
}

}  // namespace

RunResult RunClosedLoop(const ClosedLoopOptions& options, const RunOptions& run,
                        const VariantRegistry& registry) {
  using Clock = std::chrono::steady_clock;
  RunResult result;
  result.variant = options.variant;
  const auto wall0 = Clock::now();
  ClosedLoop loop = BuildClosedLoop(options, registry);  // build errors are programming errors: they throw

  Simulator sim(*loop.diagram, loop.options.simulator);
  auto last_print = wall0;
  bool printed = false;
  const double t_final = run.t_final;
  const std::string label = run.label.empty() ? loop.options.variant : run.label;

  GuardedRunOptions guarded;
  guarded.state_limit = run.state_limit;
  long steps = 0;  // the simulator's statistics are final only after AdvanceTo
  guarded.monitor = [&](const Context& context) {
    ++steps;
    if (run.progress) {
      const auto now = Clock::now();
      if (now - wall0 > std::chrono::seconds(1) && now - last_print > std::chrono::milliseconds(500)) {
        last_print = now;
        printed = true;
        *run.progress << "\r[" << label << "] t = " << std::fixed << std::setprecision(3) << context.time()
                      << " / " << t_final << " s, " << steps << " steps, "
                      << std::chrono::duration<double>(now - wall0).count() << " s wall" << std::flush;
        run.progress->unsetf(std::ios::fixed);
      }
    }
    return MonitorStatus::Continue();
  };
  const GuardedRunOutcome outcome = RunGuarded(sim, t_final, guarded);
  result.t_reached = outcome.t_reached;
  result.status = outcome.message;
  result.completed = outcome.ending == GuardedRunOutcome::Ending::kCompleted;
  result.diverged = !result.completed;
  result.stats = sim.stats();
  if (printed && run.progress) *run.progress << "\n";
  if (loop.logger) result.trace = AssembleTrace(loop, loop.logger->GetLog(sim.get_context()));
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  if (run.progress && (printed || !result.completed))
    *run.progress << "[" << label << "] " << result.status << " (" << result.stats.steps << " steps, "
                  << std::setprecision(3) << result.wall_s << " s wall)\n";
  return result;
}

// ---- metrics ----------------------------------------------------------------------------

namespace {

template <class F>
ErrorStats Stats(const Trace& trace, F error) {
  ErrorStats s;
  const int ct = trace.column("t");
  double sum_all = 0, sum_late = 0;
  long n_all = 0, n_late = 0;
  for (const auto& row : trace.rows) {
    const double e = error(row);
    if (std::isnan(e)) continue;
    const double t = row[ct];
    s.max_all = std::max(s.max_all, e);
    sum_all += e * e;
    ++n_all;
    if (t >= 1.0 - 1e-12 && t <= 10.0 + 1e-12) {
      s.max_1_10 = std::max(s.max_1_10, e);
      sum_late += e * e;
      ++n_late;
    }
  }
  s.available = n_all > 0;
  s.rms_all = n_all ? std::sqrt(sum_all / n_all) : kNaN;
  s.rms_1_10 = n_late ? std::sqrt(sum_late / n_late) : kNaN;
  if (!n_all) s.max_all = kNaN;
  if (!n_late) s.max_1_10 = kNaN;
  return s;
}

}  // namespace

Metrics ComputeMetrics(const Trace& trace) {
  Metrics m;
  const int x = trace.column("x"), xd = trace.column("x_d");
  const int fn = trace.column("f_n"), Fd = trace.column("F_d");
  const int h1 = trace.column("x2_hat1"), h2 = trace.column("x2_hat2");
  const int d1 = trace.column("tau_j_dot1"), d2 = trace.column("tau_j_dot2");
  const int mu = trace.column("mu"), muh = trace.column("mu_hat"), v = trace.column("xd");
  const int u1 = trace.column("u1"), u2 = trace.column("u2"), ct = trace.column("t");
  m.x_err = Stats(trace, [&](const auto& r) { return std::abs(r[x] - r[xd]); });
  m.force_err = Stats(trace, [&](const auto& r) { return std::abs(r[fn] - r[Fd]); });
  m.tau_dot_err = Stats(trace, [&](const auto& r) {
    return std::max(std::abs(r[h1] - r[d1]), std::abs(r[h2] - r[d2]));  // NaN when x̂_2 is absent
  });
  m.mu_err = Stats(trace, [&](const auto& r) {
    const bool sliding = std::abs(r[v]) > 5e-3 && std::abs(r[fn]) > 0.05;
    return sliding ? std::abs(r[muh] - r[mu]) : kNaN;
  });
  for (const auto& r : trace.rows) {
    const double u = std::max(std::abs(r[u1]), std::abs(r[u2]));
    if (std::isnan(u)) continue;
    m.max_abs_u = std::max(m.max_abs_u, u);
    if (r[ct] >= 1.0 && r[ct] < 10.0 - 1e-9) m.max_abs_u_1_10 = std::max(m.max_abs_u_1_10, u);
  }
  return m;
}

// ---- run directory -----------------------------------------------------------------

const RunDirectoryLayout& PaperRunLayout() {
  static const RunDirectoryLayout layout = [] {
    RunDirectoryLayout l;
    l.folders = VariantRegistry::BuiltIn().names();
    l.files = {"trace.csv",   "metrics.json",         "metrics.md",           "diagram.dot", "diagram.svg",
               "diagram_overview.dot", "diagram_overview.svg", "ablations.md", "ablations.csv"};
    // A figure of scripts/plot_paper.gp ("fig<NN>_...") or plot_ablations.gp
    // ("ablation_..."), PNG or SVG; other images in figures/ are not a run's
    // (unless a marker lists them).
    l.is_figure = [](const std::string& name) {
      const std::filesystem::path p(name);
      if (p.extension() != ".png" && p.extension() != ".svg") return false;
      if (name.rfind("ablation_", 0) == 0) return true;
      size_t digits = 0;
      while (3 + digits < name.size() && std::isdigit(static_cast<unsigned char>(name[3 + digits]))) ++digits;
      return name.rfind("fig", 0) == 0 && digits > 0 && name[3 + digits] == '_';
    };
    // The fixed-name temporaries of older versions: gnuplot's folder, dot's output.
    l.old_temporaries = {".tmp", "diagram.svg.tmp", "diagram_overview.svg.tmp"};
    return l;
  }();
  return layout;
}

}  // namespace blockwork::diagrams
