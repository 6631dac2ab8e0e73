// A study's output folder and journal: see StudyRecorder in run_study.h and
// docs/studies.md, "Output" and "Nothing is lost".
//
// The journal, journal.txt, is text: a header written once at the start,
//   blockwork study journal 1
//   version <blockwork version>
//   run <run id>
//   study <the study file's path>
//   file <SHA-256> <path>          (every file the study read)
//   cases <number of cases>
//   columns <results.csv's header>
//   begin
// then one line per finished case, appended and flushed as it finishes:
//   case <id> <status> <results.csv row> <timing.csv row> <check>
// the fields separated by tabs, <check> the first 16 hex digits of the
// SHA-256 of everything before its tab. A line without its newline or
// whose check fails (a kill during the write) is dropped on resume.
#include <blockwork/studies/run_study.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/run_directory.h>
#include <blockwork/io/numbers.h>
#include <blockwork/studies/study_plot.h>

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace blockwork::studies {

namespace {

constexpr const char* kMagic = "blockwork study journal 1";
constexpr const char* kProgram = "blockwork sweep";

std::string Check(const std::string& text) { return Sha256Hex(text).substr(0, 16); }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Absolute(const std::string& path) {
  if (path.empty() || path.front() == '<') return path;
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

// (absolute path, SHA-256 when loaded) of every file the study read that is
// a file ("<text>" is not).
std::vector<std::pair<std::string, std::string>> FileHashes(const StudyFile& study) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t k = 0; k < study.files_read.size() && k < study.file_sha256.size(); ++k)
    if (!study.file_sha256[k].empty()) out.emplace_back(Absolute(study.files_read[k]), study.file_sha256[k]);
  return out;
}

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t tab = line.find('\t', begin);
    out.push_back(line.substr(begin, tab == std::string::npos ? std::string::npos : tab - begin));
    if (tab == std::string::npos) return out;
    begin = tab + 1;
  }
}

std::string Header(const StudyFile& study, const StudyLayout& layout, const std::string& run_id) {
  std::string h = std::string(kMagic) + "\nversion\t" + BLOCKWORK_VERSION + "\nrun\t" + run_id + "\nstudy\t" +
                  Absolute(study.path) + "\n";
  for (const auto& [path, hash] : FileHashes(study)) h += "file\t" + hash + "\t" + path + "\n";
  h += "cases\t" + std::to_string(CaseCount(study)) + "\ncolumns\t" + layout.results_header() + "\nbegin\n";
  return h;
}

// The header of a journal, and the offset of its first case line.
struct JournalHeader {
  std::map<std::string, std::string> fields;  // version, run, study, cases, columns
  std::vector<std::pair<std::string, std::string>> files;  // (path, hash)
  std::size_t end{0};
};

JournalHeader ReadHeader(const std::string& text, const std::string& path) {
  JournalHeader h;
  std::size_t at = 0;
  bool first = true;
  for (;;) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) throw Error("'" + path + "' is not a whole study journal: its header is cut short");
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    if (first) {
      if (line != kMagic) throw Error("'" + path + "' is not a study journal (its first line is not '" + kMagic + "')");
      first = false;
      continue;
    }
    if (line == "begin") break;
    const std::vector<std::string> f = SplitTabs(line);
    if (f[0] == "file" && f.size() == 3) h.files.emplace_back(f[2], f[1]);
    else if (f.size() >= 2) h.fields[f[0]] = line.substr(f[0].size() + 1);
  }
  h.end = at;
  return h;
}

std::string JournalPath(const std::string& dir) { return (std::filesystem::path(dir) / StudyRecorder::kJournal).string(); }

bool IsFailure(CaseStatus s) { return s != CaseStatus::kCompleted && s != CaseStatus::kStopped; }

std::string JsonNumber(double x) { return std::isfinite(x) ? io::FormatNumber(x) : "null"; }

std::string JsonList(const std::vector<std::string>& items, bool quote = true) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + (quote ? JsonString(items[i]) : items[i]);
  return out + "]";
}

std::string Machine() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  struct utsname u {};
  const bool have_uname = uname(&u) == 0;
  return "{\"hostname\": " + JsonString(host) + ", \"os\": " +
         JsonString(have_uname ? std::string(u.sysname) + " " + u.release + " " + u.machine : "unknown") +
         ", \"cores\": " + std::to_string(std::thread::hardware_concurrency()) + "}";
}

std::string ParameterJson(const ParameterAxis& a) {
  std::string out = "{\"path\": " + JsonString(a.path) + ", \"kind\": " + JsonString(to_string(a.kind));
  switch (a.kind) {
    case ParameterAxis::Kind::kValues: out += ", \"values\": " + JsonList(a.values); break;
    case ParameterAxis::Kind::kRange:
      out += ", \"values\": " + JsonList(a.values) + ", \"spacing\": " + (a.log_spacing ? "\"log\"" : "\"linear\"");
      break;
    case ParameterAxis::Kind::kUniform:
    case ParameterAxis::Kind::kLogUniform: out += ", \"low\": " + JsonNumber(a.a) + ", \"high\": " + JsonNumber(a.b); break;
    case ParameterAxis::Kind::kNormal: out += ", \"mean\": " + JsonNumber(a.a) + ", \"std\": " + JsonNumber(a.b); break;
    case ParameterAxis::Kind::kSeed: break;
  }
  out += ", \"entries\": " + std::to_string(a.size) + ", \"per_entry\": " + (a.per_entry ? "true" : "false") +
         ", \"columns\": " + JsonList(a.columns()) + "}";
  return out;
}

std::string MetricJson(const io::MetricDescription& m) {
  return "{\"name\": " + JsonString(m.name) + ", \"kind\": " + JsonString(io::to_string(m.kind)) +
         ", \"of\": " + JsonString(m.of) + ", \"minus\": " + JsonString(m.minus) + ", \"window\": [" +
         JsonNumber(m.t_begin) + ", " + JsonNumber(m.t_end) + "], \"components\": " +
         JsonString(m.components == io::MetricDescription::Components::kEach ? "each" : "max") + "}";
}

}  // namespace

RunDirectoryLayout StudyRunLayout() {
  RunDirectoryLayout layout;
  layout.files = {"results.csv", "timing.csv", "study.json", StudyRecorder::kJournal};
  layout.is_figure = [](const std::string& name) {
    return name.size() > 4 && (name.compare(name.size() - 4, 4, ".svg") == 0 || name.compare(name.size() - 4, 4, ".dat") == 0);
  };
  return layout;
}

std::string JournaledStudyPath(const std::string& dir) {
  const std::string path = JournalPath(dir);
  if (!std::filesystem::is_regular_file(path))
    throw Error("'" + dir + "' holds no study journal ('" + StudyRecorder::kJournal + "'); nothing to resume");
  return ReadHeader(ReadAll(path), path).fields["study"];
}

StudyRecorder::StudyRecorder(const StudyFile& study, const StudyLayout& layout, std::string dir, bool resume)
    : study_(study), layout_(layout), dir_(std::move(dir)) {
  const std::string path = JournalPath(dir_);
  const std::string marker = (std::filesystem::path(dir_) / kRunMarker).string();
  const long total = CaseCount(study);
  if (!resume) {
    CreateFolders(dir_);
    if (std::filesystem::exists(path) && !std::filesystem::exists(marker)) {
      throw Error("'" + dir_ + "' holds an unfinished study (a journal and no completion marker); finish it with " +
                  "`blockwork sweep --resume " + dir_ + "`, or remove it, or choose another folder");
    }
    ClearRunDirectory(dir_, StudyRunLayout());
    run_id_ = NewRunId();
    const std::string header = Header(study, layout, run_id_);
    journal_ = std::fopen(path.c_str(), "wb");
    if (!journal_ || std::fputs(header.c_str(), journal_) < 0 || std::fflush(journal_) != 0)
      throw Error("cannot write the study journal '" + path + "': " + std::strerror(errno));
    return;
  }

  if (!std::filesystem::is_regular_file(path))
    throw Error("cannot resume '" + dir_ + "': it holds no study journal ('" + kJournal + "')");
  if (std::filesystem::exists(marker))
    throw Error("cannot resume '" + dir_ + "': the study there is finished (" + kRunMarker + " is written)");
  const std::string text = ReadAll(path);
  JournalHeader h = ReadHeader(text, path);
  const std::string why = "cannot resume '" + dir_ + "': ";
  if (h.fields["version"] != BLOCKWORK_VERSION)
    throw Error(why + "its journal was written by blockwork " + h.fields["version"] + ", this is " + BLOCKWORK_VERSION +
                "; start the study again in a new folder");
  if (h.fields["study"] != Absolute(study.path))
    throw Error(why + "its journal is of the study '" + h.fields["study"] + "', not '" + Absolute(study.path) + "'");
  const auto now = FileHashes(study);
  for (const auto& [file, hash] : h.files) {
    const auto it = std::find_if(now.begin(), now.end(), [&](const auto& x) { return x.first == file; });
    if (it == now.end())
      throw Error(why + "the study no longer reads '" + file + "' (a file it read when it began)");
    if (it->second != hash)
      throw Error(why + "'" + file + "' changed since the study began (SHA-256 " + hash.substr(0, 12) + "... then, " +
                  it->second.substr(0, 12) + "... now); run the study again in a new folder");
  }
  for (const auto& [file, hash] : now) {
    if (std::none_of(h.files.begin(), h.files.end(), [&](const auto& x) { return x.first == file; }))
      throw Error(why + "the study now reads '" + file + "', which it did not when it began");
  }
  if (h.fields["cases"] != std::to_string(total) || h.fields["columns"] != layout.results_header())
    throw Error(why + "the study's cases or columns differ from its journal's");
  run_id_ = h.fields["run"];

  // Every intact case line; the journal is rewritten with them alone, so
  // that a torn last line does not run into the next one appended.
  std::string kept = text.substr(0, h.end);
  std::size_t at = h.end;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // a torn last line
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    const std::size_t last_tab = line.rfind('\t');
    if (last_tab == std::string::npos || Check(line.substr(0, last_tab)) != line.substr(last_tab + 1)) continue;
    const std::vector<std::string> f = SplitTabs(line.substr(0, last_tab));
    if (f.size() < 5 || f[0] != "case") continue;
    CaseRecord r;
    try {
      r.id = std::stol(f[1]);
    } catch (const std::exception&) {
      continue;
    }
    if (r.id < 0 || r.id >= total || records_.count(r.id)) continue;
    int status = -1;
    for (int s = 0; s < kCaseStatusCount; ++s)
      if (to_string(static_cast<CaseStatus>(s)) == f[2]) status = s;
    if (status < 0) continue;
    r.status = static_cast<CaseStatus>(status);
    const std::size_t timing_tab = line.rfind('\t', last_tab - 1);
    const std::size_t row_begin = f[0].size() + f[1].size() + f[2].size() + 3;
    r.row = line.substr(row_begin, timing_tab - row_begin);
    r.timing = line.substr(timing_tab + 1, last_tab - timing_tab - 1);
    if (IsFailure(r.status)) ++failed_;
    records_.emplace(r.id, std::move(r));
    kept += line + "\n";
  }
  resumed_ = static_cast<long>(records_.size());
  WriteFileAtomically(path, kept, kProgram);
  journal_ = std::fopen(path.c_str(), "ab");
  if (!journal_) throw Error("cannot append to the study journal '" + path + "': " + std::strerror(errno));
}

StudyRecorder::~StudyRecorder() {
  if (journal_) std::fclose(journal_);
}

std::vector<long> StudyRecorder::pending(long total) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<long> out;
  for (long id = 0; id < total; ++id)
    if (!records_.count(id)) out.push_back(id);
  return out;
}

void StudyRecorder::Record(const CaseRecord& record) {
  const std::string body = "case\t" + std::to_string(record.id) + "\t" + to_string(record.status) + "\t" + record.row +
                           "\t" + record.timing;
  const std::string line = body + "\t" + Check(body) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (records_.count(record.id)) throw Error("StudyRecorder::Record: case " + std::to_string(record.id) + " recorded twice");
  // One fwrite and a flush: a kill leaves at most this line torn, and the
  // resume drops it.
  if (std::fwrite(line.data(), 1, line.size(), journal_) != line.size() || std::fflush(journal_) != 0)
    throw Error("cannot append to the study journal in '" + dir_ + "': " + std::strerror(errno));
  if (IsFailure(record.status)) ++failed_;
  records_.emplace(record.id, record);
}

std::pair<long, long> StudyRecorder::done_and_failed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {static_cast<long>(records_.size()), failed_};
}

void StudyRecorder::Finish(StudySummary& summary, bool plot, std::ostream* notes) {
  std::lock_guard<std::mutex> lock(mutex_);
  const long total = CaseCount(study_);
  std::string results = layout_.results_header() + "\n", timing = StudyLayout::timing_header() + "\n";
  summary.counts = {};
  for (long id = 0; id < total; ++id) {
    const auto it = records_.find(id);
    if (it == records_.end()) throw Error("StudyRecorder::Finish: case " + std::to_string(id) + " has not run");
    results += it->second.row + "\n";
    timing += it->second.timing + "\n";
    ++summary.counts[static_cast<std::size_t>(it->second.status)];
  }
  if (journal_) {
    std::fclose(journal_);
    journal_ = nullptr;
  }
  std::string json = "{\n  \"study\": " + JsonString(study_.name) + ",\n  \"run_id\": " + JsonString(run_id_) +
                     ",\n  \"study_file\": " + JsonString(Absolute(study_.path)) +
                     ",\n  \"diagram_file\": " + JsonString(Absolute(study_.diagram_path)) +
                     ",\n  \"software\": {\"program\": \"blockwork\", \"version\": " + JsonString(BLOCKWORK_VERSION) +
                     ", \"compiler\": " + JsonString(__VERSION__) + "},\n  \"machine\": " + Machine() +
                     ",\n  \"seed\": " + std::to_string(study_.seed) + ",\n  \"samples\": " +
                     std::to_string(study_.samples) + ",\n  \"sampling\": " + JsonString(to_string(study_.sampling)) +
                     ",\n  \"t_final\": " + (study_.t_final ? JsonNumber(*study_.t_final) : "null") +
                     ",\n  \"limits\": {\"max_steps\": " + std::to_string(study_.limits.max_steps) +
                     ", \"max_rhs_evaluations\": " + std::to_string(study_.limits.max_rhs_evaluations) +
                     ", \"wall_s\": " + JsonNumber(study_.limits.wall_s) + "},\n  \"parameters\": [";
  for (std::size_t k = 0; k < study_.parameters.size(); ++k)
    json += std::string(k ? "," : "") + "\n    " + ParameterJson(study_.parameters[k]);
  json += "\n  ],\n  \"metrics\": [";
  for (std::size_t k = 0; k < study_.metrics.size(); ++k)
    json += std::string(k ? "," : "") + "\n    " + MetricJson(study_.metrics[k]);
  json += "\n  ],\n  \"columns\": {\"parameters\": " + JsonList(layout_.parameter_columns) +
          ", \"metrics\": " + JsonList(layout_.metric_columns) + "},\n  \"files\": [";
  const auto hashes = FileHashes(study_);
  for (std::size_t k = 0; k < hashes.size(); ++k)
    json += std::string(k ? "," : "") + "\n    {\"path\": " + JsonString(hashes[k].first) +
            ", \"sha256\": " + JsonString(hashes[k].second) + "}";
  json += "\n  ],\n  \"totals\": {\"cases\": " + std::to_string(total);
  for (int s = 0; s < kCaseStatusCount; ++s)
    json += ", " + JsonString(to_string(static_cast<CaseStatus>(s))) + ": " + std::to_string(summary.counts[static_cast<std::size_t>(s)]);
  json += ", \"resumed\": " + std::to_string(summary.resumed) + ", \"ran\": " + std::to_string(summary.ran) +
          ", \"threads\": " + std::to_string(summary.threads) + ", \"ranks\": " + std::to_string(summary.ranks) +
          ", \"wall_s\": " + JsonNumber(summary.wall_s) + ", \"case_s\": " + JsonNumber(summary.case_s) + "}\n}\n";

  try {
    const std::filesystem::path d(dir_);
    WriteFileAtomically((d / "results.csv").string(), results, kProgram);
    WriteFileAtomically((d / "timing.csv").string(), timing, kProgram);
    WriteFileAtomically((d / "study.json").string(), json, kProgram);
    summary.written = {"results.csv", "timing.csv", "study.json", kJournal};
    if (plot) {
      for (const std::string& f : PlotStudy(study_, layout_, results, dir_, notes)) summary.written.push_back(f);
    }
    WriteRunMarker(dir_, run_id_, kProgram, summary.written, "completed");
  } catch (const Error& e) {
    throw StudyOutputError(std::string(e.what()) + " (every case is in the journal: `blockwork sweep --resume " + dir_ +
                           "` writes the output without running any)");
  }
  summary.written.push_back(kRunMarker);
}

}  // namespace blockwork::studies
