// Running a study's cases: see run_study.h. The output folder and the
// journal are in study_recorder.cc.
#include <blockwork/studies/run_study.h>

#include <blockwork/io/metrics.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/path.h>
#include <blockwork/io/run.h>
#include <blockwork/studies/csv.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace blockwork::studies {

std::string to_string(CaseStatus status) {
  switch (status) {
    case CaseStatus::kCompleted: return "completed";
    case CaseStatus::kStopped: return "stopped";
    case CaseStatus::kFailed: return "failed";
    case CaseStatus::kTooSlow: return "too_slow";
    case CaseStatus::kTimedOut: return "timed_out";
    case CaseStatus::kInvalid: return "invalid";
  }
  return "?";
}

std::string StudyLayout::results_header() const {
  std::vector<std::string> cells{"case"};
  cells.insert(cells.end(), parameter_columns.begin(), parameter_columns.end());
  cells.insert(cells.end(), metric_columns.begin(), metric_columns.end());
  cells.insert(cells.end(), {"status", "t_reached", "steps", "rhs_evaluations", "message"});
  return CsvLine(cells);
}

std::string StudyLayout::timing_header() { return "case,rank,thread,build_s,run_s"; }

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The file a case runs: the study's end time and metrics, and only the
// logged ports the metrics read (all loggers sample at the one period, so
// the run takes the same steps with fewer of them; with none read, the
// first port stays, keeping the sample times).
void PrepareCaseFile(const StudyFile& study, io::DiagramFile& file) {
  file.metrics = study.metrics;
  std::vector<std::string> read;
  for (const io::MetricDescription& m : study.metrics) {
    for (const std::string* signal : {&m.of, &m.minus}) {
      if (signal->empty()) continue;
      io::Path p = io::ParsePath(*signal);
      p.indices.clear();
      read.push_back(p.ToString());
    }
  }
  io::LogDescription& log = file.log;
  if (log.ports.empty()) return;
  io::LogDescription kept = log;
  kept.ports.clear();
  kept.port_where.clear();
  for (std::size_t k = 0; k < log.ports.size(); ++k) {
    if (std::find(read.begin(), read.end(), log.ports[k]) == read.end()) continue;
    kept.ports.push_back(log.ports[k]);
    if (k < log.port_where.size()) kept.port_where.push_back(log.port_where[k]);
  }
  if (kept.ports.empty()) {
    kept.ports.push_back(log.ports[0]);
    if (!log.port_where.empty()) kept.port_where.push_back(log.port_where[0]);
  }
  log = std::move(kept);
}

io::RunSettings CaseSettings(const StudyFile& study) {
  io::RunSettings settings;
  settings.t_final = study.t_final;
  settings.limits = study.limits;
  return settings;
}

CaseStatus StatusOf(io::RunStatus s) {
  switch (s) {
    case io::RunStatus::kCompleted: return CaseStatus::kCompleted;
    case io::RunStatus::kStopped: return CaseStatus::kStopped;
    case io::RunStatus::kFailed: return CaseStatus::kFailed;
    case io::RunStatus::kTooSlow: return CaseStatus::kTooSlow;
    case io::RunStatus::kTimedOut: return CaseStatus::kTimedOut;
  }
  return CaseStatus::kFailed;
}

std::string Seconds6(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", s);
  return buffer;
}


// The blocks a case's settings name, in the scratch file and in the
// study's: their parameters are put back when the case is built (or
// failed to), whatever the settings did to them.
class Touched {
 public:
  Touched(io::DiagramFile& scratch, const io::DiagramFile& base, const std::vector<io::ParameterSetting>& settings) {
    for (const io::ParameterSetting& s : settings) {
      io::BlockDescription* to = Find(scratch.diagram, s.path);
      const io::BlockDescription* from = Find(const_cast<io::DiagramDescription&>(base.diagram), s.path);
      if (to && from) blocks_.emplace_back(to, from);
    }
  }
  ~Touched() {
    for (const auto& [to, from] : blocks_) {
      to->numbers = from->numbers;
      to->strings = from->strings;
      to->parameter_where = from->parameter_where;
    }
  }
  Touched(const Touched&) = delete;
  Touched& operator=(const Touched&) = delete;

 private:
  // The block a parameter path names, or nullptr (SetParameter reports it).
  static io::BlockDescription* Find(io::DiagramDescription& d, const std::string& path) {
    io::Path p;
    try {
      p = io::ParsePath(path);
    } catch (const Error&) {
      return nullptr;
    }
    io::DiagramDescription* in = &d;
    io::BlockDescription* b = nullptr;
    for (const std::string& name : p.blocks) {
      if (!in || !(b = in->FindBlock(name))) return nullptr;
      in = b->diagram.get();
    }
    return b;
  }
  std::vector<std::pair<io::BlockDescription*, const io::BlockDescription*>> blocks_;
};

// A case's value as YAML: a number or a list of numbers in the form
// io::FormatNumber writes (every range point and draw) made directly, the
// rest (a listed value) parsed.
io::YamlNode ParseValue(const std::string& text, const io::SourcePosition& where) {
  auto plain = [](const std::string& t) {
    if (t.empty()) return false;
    for (char c : t)
      if (!std::isdigit(static_cast<unsigned char>(c)) && c != '-' && c != '+' && c != '.' && c != 'e') return false;
    return true;
  };
  auto scalar = [&](std::string t) {
    io::YamlNode n;
    n.kind = io::YamlNode::Kind::kScalar;
    n.value = std::move(t);
    n.where = where;
    return n;
  };
  if (plain(text)) return scalar(text);
  if (text.size() > 2 && text.front() == '[' && text.back() == ']') {
    io::YamlNode list;
    list.kind = io::YamlNode::Kind::kSequence;
    list.where = where;
    std::size_t at = 1;
    bool ok = true;
    while (ok && at < text.size()) {
      const std::size_t end = std::min(text.find(", ", at), text.size() - 1);
      const std::string item = text.substr(at, end - at);
      ok = plain(item);
      list.items.push_back(scalar(item));
      at = end + 2;
    }
    if (ok) return list;
  }
  return io::ParseYaml(text, where.ToString());
}

}  // namespace

StudyLayout MakeStudyLayout(const StudyFile& study, const BlockRegistry& registry) {
  StudyLayout layout;
  for (const ParameterAxis& a : study.parameters) {
    const std::vector<std::string> c = a.columns();
    layout.parameter_columns.insert(layout.parameter_columns.end(), c.begin(), c.end());
  }
  io::DiagramFile file = study.diagram;
  PrepareCaseFile(study, file);
  const io::PreparedRun prepared(file, CaseSettings(study), registry);
  io::LoggedData shape;
  for (const io::LoggedPort& port : prepared.built().logged)
    shape.signals.push_back({port.path, std::vector<std::vector<double>>(static_cast<std::size_t>(port.size))});
  for (const io::MetricValue& m : io::EvaluateMetrics(study.metrics, shape)) layout.metric_columns.push_back(m.name);
  return layout;
}

CaseRecord RunCase(const StudyFile& study, const StudyLayout& layout, const StudyCase& study_case,
                   const CasePlace& place, const BlockRegistry& registry) {
  return CaseRunner(study, layout, registry).Run(study_case, place);
}

CaseRunner::CaseRunner(const StudyFile& study, const StudyLayout& layout, const BlockRegistry& registry)
    : study_(study), layout_(layout), registry_(registry), file_(study.diagram) {
  PrepareCaseFile(study, file_);
}

CaseRecord CaseRunner::Run(const StudyCase& study_case, const CasePlace& place) {
  const auto t0 = Clock::now();
  auto t1 = t0, t2 = t0;
  CaseRecord record;
  record.id = study_case.id;
  std::vector<std::string> metric_cells(layout_.metric_columns.size());
  double t_reached = 0.0;
  long steps = 0, rhs = 0;
  std::string message;
  try {
    std::unique_ptr<io::PreparedRun> prepared;
    {
      const Touched touched(file_, study_.diagram, study_case.settings);
      const io::SourcePosition where{"case " + std::to_string(study_case.id)};
      for (const io::ParameterSetting& s : study_case.settings)
        io::SetParameter(file_, s.path, ParseValue(s.value, where), registry_, where);
      prepared = std::make_unique<io::PreparedRun>(file_, CaseSettings(study_), registry_);
    }  // the touched blocks' parameters are the study's again
    t1 = Clock::now();
    const io::RunResult r = prepared->Run();
    t2 = Clock::now();
    record.status = StatusOf(r.status);
    t_reached = r.t_reached;
    steps = r.stats.steps;
    rhs = r.stats.rhs_evals;
    message = r.reason;
    for (const io::MetricValue& m : r.metrics) {
      const auto at = std::find(layout_.metric_columns.begin(), layout_.metric_columns.end(), m.name);
      if (at == layout_.metric_columns.end()) {
        message += std::string(message.empty() ? "" : "; ") + "metric '" + m.name +
                   "' has no column (its size changed with the case's values)";
        continue;
      }
      metric_cells[static_cast<std::size_t>(at - layout_.metric_columns.begin())] = io::FormatNumber(m.value);
      if (!m.note.empty()) message += std::string(message.empty() ? "" : "; ") + m.name + ": " + m.note;
    }
  } catch (const std::exception& e) {
    // A value a block rejects, a diagram that no longer builds: this case's
    // own trouble, not the study's.
    record.status = CaseStatus::kInvalid;
    message = e.what();
    t1 = t2 = Clock::now();
  }
  std::vector<std::string> cells{std::to_string(study_case.id)};
  cells.insert(cells.end(), study_case.cells.begin(), study_case.cells.end());
  cells.insert(cells.end(), metric_cells.begin(), metric_cells.end());
  cells.insert(cells.end(), {to_string(record.status), io::FormatNumber(t_reached), std::to_string(steps),
                             std::to_string(rhs), message});
  record.row = CsvLine(cells);
  record.timing = CsvLine({std::to_string(study_case.id), std::to_string(place.rank), std::to_string(place.thread),
                           Seconds6(Seconds(t0, t1)), Seconds6(Seconds(t1, t2))});
  return record;
}

void KeepFreedMemoryMapped() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

StudySummary RunStudy(const StudyFile& study, const StudyOptions& options) {
  if (options.threads < 1 || options.threads > 4096)
    throw Error("RunStudy: threads is " + std::to_string(options.threads) + "; expected 1..4096");
  if (options.out.empty()) throw Error("RunStudy: no output folder (StudyOptions::out)");
  const BlockRegistry& registry = options.registry ? *options.registry : io::StandardBlockRegistry();
  const auto t0 = Clock::now();
  const StudyLayout layout = MakeStudyLayout(study, registry);
  const std::vector<StudyCase> cases = GenerateCases(study);
  StudyRecorder recorder(study, layout, options.out, options.resume);
  const std::vector<long> pending = recorder.pending(static_cast<long>(cases.size()));

  StudySummary summary;
  summary.total = static_cast<long>(cases.size());
  summary.resumed = recorder.resumed();
  summary.threads = options.threads;
  std::atomic<std::size_t> next{0};
  std::atomic<int> running{options.threads};
  std::vector<double> case_s(static_cast<std::size_t>(options.threads), 0.0);
  std::vector<std::thread> workers;
  for (int w = 0; w < options.threads; ++w) {
    workers.emplace_back([&, w] {
      CaseRunner runner(study, layout, registry);
      for (std::size_t i = next++; i < pending.size(); i = next++) {
        const auto a = Clock::now();
        recorder.Record(runner.Run(cases[static_cast<std::size_t>(pending[i])], {0, w}));
        case_s[static_cast<std::size_t>(w)] += Seconds(a, Clock::now());
      }
      --running;
    });
  }
  auto report = [&] {
    if (!options.progress) return;
    const auto [done, failed] = recorder.done_and_failed();
    options.progress({done, failed, summary.total, summary.resumed, Seconds(t0, Clock::now())});
  };
  // The calling thread only reports progress; it wakes every 20 ms to see
  // whether the workers are done.
  auto last = Clock::now();
  while (running.load() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (Seconds(last, Clock::now()) >= options.progress_interval_s) {
      last = Clock::now();
      report();
    }
  }
  for (std::thread& t : workers) t.join();
  report();
  summary.ran = static_cast<long>(pending.size());
  for (double s : case_s) summary.case_s += s;
  summary.wall_s = Seconds(t0, Clock::now());
  recorder.Finish(summary, options.plot, options.notes);
  return summary;
}

}  // namespace blockwork::studies
