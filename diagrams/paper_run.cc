#include <blockwork/diagrams/paper_run.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/guarded_run.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <random>
#include <set>
#include <sstream>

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

// ---- run directories ----------------------------------------------------------------

namespace {
// The current UTC time in strftime's `format`.
std::string UtcNow(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char when[32];
  std::strftime(when, sizeof when, format, &utc);
  return when;
}
}  // namespace

std::string NewRunId() {
  const std::string when = UtcNow("%Y%m%dT%H%M%SZ");
  std::random_device random;
  char tag[16];
  std::snprintf(tag, sizeof tag, "%08x", static_cast<unsigned>(random()));
  return std::string(when) + "-" + std::to_string(::getpid()) + "-" + tag;
}

namespace {

// FIPS 180-4 SHA-256 (checked against sha256sum in tests/hardening).
class Sha256 {
 public:
  void Update(const unsigned char* p, size_t n) {
    bits_ += static_cast<uint64_t>(n) * 8;
    while (n > 0) {
      const size_t take = std::min(n, sizeof block_ - used_);
      std::copy(p, p + take, block_ + used_);
      used_ += take;
      p += take;
      n -= take;
      if (used_ == sizeof block_) {
        Compress();
        used_ = 0;
      }
    }
  }
  std::string HexDigest() {
    const uint64_t bits = bits_;
    const unsigned char one = 0x80, zero = 0;
    Update(&one, 1);
    while (used_ != 56) Update(&zero, 1);
    unsigned char length[8];
    for (int i = 0; i < 8; ++i) length[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
    Update(length, 8);
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (uint32_t word : h_)
      for (int shift = 28; shift >= 0; shift -= 4) out += hex[(word >> shift) & 0xf];
    return out;
  }

 private:
  static uint32_t Rotr(uint32_t x, int r) { return (x >> r) | (x << (32 - r)); }
  void Compress() {
    static const uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
        0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
        0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
        0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
        0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
        0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
        0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
    uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = uint32_t(block_[4 * i]) << 24 | uint32_t(block_[4 * i + 1]) << 16 | uint32_t(block_[4 * i + 2]) << 8 |
             uint32_t(block_[4 * i + 3]);
    for (int i = 16; i < 64; ++i) {
      const uint32_t s0 = Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const uint32_t s1 = Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], h = h_[7];
    for (int i = 0; i < 64; ++i) {
      const uint32_t t1 = h + (Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
      const uint32_t t2 = (Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
      h = g;
      g = f;
      f = e;
      e = d + t1;
      d = c;
      c = b;
      b = a;
      a = t1 + t2;
    }
    h_[0] += a, h_[1] += b, h_[2] += c, h_[3] += d, h_[4] += e, h_[5] += f, h_[6] += g, h_[7] += h;
  }

  uint32_t h_[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  unsigned char block_[64]{};
  size_t used_{0};
  uint64_t bits_{0};
};

namespace fs = std::filesystem;

// What one run of paper_reproduction writes in a variant's folder (and, for
// the ablation tables, in the top folder); figures/ holds its PNG and SVG
// figures.
const std::vector<std::string>& RunFileNames() {
  static const std::vector<std::string> names = {
      "trace.csv",   "metrics.json",         "metrics.md",           "diagram.dot", "diagram.svg",
      "diagram_overview.dot", "diagram_overview.svg", "ablations.md", "ablations.csv"};
  return names;
}

// A figure of scripts/plot_paper.gp ("fig<NN>_...") or plot_ablations.gp
// ("ablation_..."), PNG or SVG; other images in figures/ are not a run's
// (unless a marker lists them).
bool IsFigure(const fs::path& p) {
  if (p.extension() != ".png" && p.extension() != ".svg") return false;
  const std::string name = p.filename().string();
  if (name.rfind("ablation_", 0) == 0) return true;
  size_t digits = 0;
  while (3 + digits < name.size() && std::isdigit(static_cast<unsigned char>(name[3 + digits]))) ++digits;
  return name.rfind("fig", 0) == 0 && digits > 0 && name[3 + digits] == '_';
}

// The folders a run may write: `root` and root/<variant> for each built-in variant.
std::vector<fs::path> RunFolders(const fs::path& root) {
  std::vector<fs::path> folders = {root};
  for (const std::string& name : VariantRegistry::BuiltIn().names()) folders.push_back(root / name);
  return folders;
}

bool IsInside(const std::string& relative) {
  const fs::path p(relative);
  if (relative.empty() || p.is_absolute()) return false;
  for (const fs::path& part : p)
    if (part.empty() || part == "." || part == "..") return false;
  return true;
}

std::string ReadAll(const fs::path& path, bool* ok = nullptr) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (ok) *ok = static_cast<bool>(in) || in.eof();
  return s.str();
}

// The text between `open` (at `at`) and the next '"' (none of the values
// written here has an escape); advances `at` past it. False if not there.
bool TakeQuoted(const std::string& text, size_t& at, const std::string& open, std::string& value) {
  if (text.compare(at, open.size(), open) != 0) return false;
  const size_t begin = at + open.size();
  const size_t end = text.find('"', begin);
  if (end == std::string::npos) return false;
  value = text.substr(begin, end - begin);
  at = end + 1;
  return true;
}

// The value of "key": "..." in a JSON text ("" if absent).
std::string JsonStringValue(const std::string& json, const std::string& key) {
  const std::string open = "\"" + key + "\": \"";
  size_t at = json.find(open);
  std::string value;
  if (at == std::string::npos || !TakeQuoted(json, at, open, value)) return "";
  return value;
}

struct MarkerEntry {
  std::string path, sha256;
  uintmax_t size{0};
};
struct Marker {
  bool found{false};
  std::string run_id;
  std::vector<MarkerEntry> files;
};

Marker ReadMarker(const fs::path& root) {
  Marker m;
  bool ok = false;
  const std::string text = ReadAll(root / kRunMarker, &ok);
  if (!fs::is_regular_file(root / kRunMarker) || !ok) return m;
  m.found = true;
  m.run_id = JsonStringValue(text, "run_id");
  // {"path": "...", "size": N, "sha256": "<64 hex digits>"}, one a line.
  const std::string open = "{\"path\": \"";
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
    MarkerEntry e;
    std::string size;
    if (!TakeQuoted(text, at, open, e.path)) break;
    const std::string size_key = ", \"size\": ";
    if (text.compare(at, size_key.size(), size_key) != 0) continue;
    at += size_key.size();
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at]))) size += text[at++];
    if (size.empty() || size.size() > 19 || !TakeQuoted(text, at, ", \"sha256\": \"", e.sha256)) continue;
    if (e.sha256.size() != 64 || text.compare(at, 1, "}") != 0) continue;
    e.size = static_cast<uintmax_t>(std::stoull(size));
    m.files.push_back(e);
  }
  return m;
}

// The process id in a temporary's name (".<name>.tmp.<pid>.<random>" of the
// atomic writer, ".tmp.<pid>.<random>" of the figures' folder), or 0.
long TemporaryPid(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (name.empty() || name[0] != '.' || at == std::string::npos) return 0;
  const std::string rest = name.substr(at + 5);  // "<pid>.<random>"
  const size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string::npos || dot > 9 || dot + 1 == rest.size()) return 0;
  const auto alnum = [](unsigned char c) { return std::isalnum(c) != 0; };
  const auto digit = [](unsigned char c) { return std::isdigit(c) != 0; };
  if (!std::all_of(rest.begin(), rest.begin() + static_cast<long>(dot), digit) ||
      !std::all_of(rest.begin() + static_cast<long>(dot) + 1, rest.end(), alnum))
    return 0;
  return std::stol(rest.substr(0, dot));
}

bool IsTemporary(const std::string& name) {
  return TemporaryPid(name) > 0 || name == ".tmp" || name == "diagram.svg.tmp" || name == "diagram_overview.svg.tmp";
}

bool ProcessIsGone(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// Removes `p` (a file, or a folder with what is in it); throws unless it is gone.
void RemoveOrThrow(const fs::path& p, bool folder = false) {
  std::error_code ec;
  if (folder) fs::remove_all(p, ec);
  else fs::remove(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw Error("cannot remove '" + p.string() + "' of a previous run (" + ec.message() + ")");
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  Sha256 h;
  h.Update(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  return h.HexDigest();
}

void ClearRunDirectory(const std::string& dir) {
  const fs::path root(dir);
  const Marker old = ReadMarker(root);
  // The marker first: from here on the folder is not a complete run.
  RemoveOrThrow(root / kRunMarker);
  for (const MarkerEntry& f : old.files)
    if (IsInside(f.path)) RemoveOrThrow(root / f.path);
  std::error_code ec;
  for (const fs::path& folder : RunFolders(root)) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const std::string& name : RunFileNames()) RemoveOrThrow(folder / name);
    for (const fs::path& where : {folder, folder / "figures"}) {
      if (!fs::is_directory(where, ec)) continue;
      std::vector<fs::directory_entry> entries;
      for (const auto& e : fs::directory_iterator(where, ec)) entries.push_back(e);
      for (const auto& e : entries) {
        const std::string name = e.path().filename().string();
        const long pid = TemporaryPid(name);
        // Temporaries of a process that is gone (a live one's are its own).
        if ((pid > 0 && ProcessIsGone(pid)) || (pid == 0 && IsTemporary(name)))
          RemoveOrThrow(e.path(), e.is_directory(ec));
        else if (where != folder && IsFigure(e.path()) && e.is_regular_file(ec))
          RemoveOrThrow(e.path());
      }
    }
    fs::remove(folder / "figures", ec);     // when empty
    if (folder != root) fs::remove(folder, ec);  // an emptied variant folder
  }
}

void WriteRunMarker(const std::string& dir, const std::string& run_id, const std::string& program,
                    const std::vector<std::string>& files) {
  const fs::path root(dir);
  const std::string when = UtcNow("%Y-%m-%dT%H:%M:%SZ");
  std::ostringstream j;
  j << "{\n  \"run_id\": \"" << run_id << "\",\n  \"program\": \"" << program << "\",\n  \"finished\": \"" << when
    << "\",\n  \"files\": [";
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string& f = files[i];
    if (!IsInside(f) || f.find_first_of("\"\\") != std::string::npos ||
        std::any_of(f.begin(), f.end(), [](unsigned char c) { return c < 0x20; }))
      throw Error("run marker: cannot list '" + f + "' (not a plain path inside '" + dir + "')");
    bool ok = false;
    const std::string bytes = ReadAll(root / f, &ok);
    if (!ok || !fs::is_regular_file(root / f)) throw Error("run marker: cannot read '" + (root / f).string() + "'");
    j << (i ? "," : "") << "\n    {\"path\": \"" << f << "\", \"size\": " << bytes.size() << ", \"sha256\": \""
      << Sha256Hex(bytes) << "\"}";
  }
  j << "\n  ]\n}\n";
  WriteFileAtomically((root / kRunMarker).string(), j.str(), "run marker");
}

std::string CheckRunDirectory(const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return "'" + dir + "' is not a folder";
  if (!fs::exists(root / kRunMarker, ec))
    return std::string("no completion marker '") + kRunMarker + "' (the run did not finish, or is not a run folder)";
  const Marker m = ReadMarker(root);
  if (!m.found) return std::string("cannot read '") + kRunMarker + "'";
  if (m.run_id.empty()) return std::string("'") + kRunMarker + "' names no run id";
  const std::string run = "run " + m.run_id;
  std::set<std::string> listed;
  for (const MarkerEntry& f : m.files) {
    if (!IsInside(f.path)) return std::string("'") + kRunMarker + "' lists '" + f.path + "', outside the folder";
    listed.insert(f.path);
    const fs::path p = root / f.path;
    bool ok = false;
    const std::string bytes = fs::is_regular_file(p, ec) ? ReadAll(p, &ok) : std::string();
    if (!ok) return "'" + f.path + "' of " + run + " is missing or unreadable";
    if (bytes.size() != f.size)
      return "'" + f.path + "' has " + std::to_string(bytes.size()) + " bytes; " + run + " wrote " +
             std::to_string(f.size);
    if (Sha256Hex(bytes) != f.sha256) return "'" + f.path + "' is not the file " + run + " wrote (its SHA-256 differs)";
    if (p.filename() == "metrics.json") {
      const std::string id = JsonStringValue(bytes, "run_id");
      if (id != m.run_id) return "'" + f.path + "' is from run '" + id + "', the marker names " + run;
    }
  }
  // Files a run writes, or temporaries, that the marker does not list.
  for (const fs::path& folder : RunFolders(root)) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const fs::path& where : {folder, folder / "figures"}) {
      if (!fs::is_directory(where, ec)) continue;
      for (const auto& e : fs::directory_iterator(where, ec)) {
        const std::string name = e.path().filename().string();
        const std::string rel = fs::relative(e.path(), root, ec).string();
        if (IsTemporary(name)) return "'" + rel + "' is a temporary file (of a run in progress, or one that was killed)";
        const bool written_by_a_run =
            (where == folder && std::find(RunFileNames().begin(), RunFileNames().end(), name) != RunFileNames().end()) ||
            (where != folder && IsFigure(e.path()));
        if (written_by_a_run && listed.count(rel) == 0)
          return "'" + rel + "' is not listed in '" + kRunMarker + "' of " + run + " (left by another run?)";
      }
    }
  }
  return "";
}

}  // namespace blockwork::diagrams
