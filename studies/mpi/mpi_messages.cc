#include <blockwork/studies/mpi/mpi_messages.h>

#include <cstring>

namespace blockwork::studies::mpi::internal {
namespace {

void PutInt(std::string& out, std::int64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void PutReal(std::string& out, double v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void PutText(std::string& out, const std::string& s) {
  PutInt(out, static_cast<std::int64_t>(s.size()));
  out += s;
}

// Reads what Put* wrote, refusing to read past the end.
class Reader {
 public:
  Reader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  std::int64_t Int() {
    std::int64_t v = 0;
    std::memcpy(&v, Take(sizeof v), sizeof v);
    return v;
  }
  double Real() {
    double v = 0;
    std::memcpy(&v, Take(sizeof v), sizeof v);
    return v;
  }
  std::string Text() {
    const std::int64_t n = Int();
    if (n < 0) Fail();
    return std::string(Take(static_cast<size_t>(n)), static_cast<size_t>(n));
  }
  bool at_end() const { return at_ == bytes_.size(); }
  [[noreturn]] void Fail() const {
    throw Error(what_ + ": a torn message (" + std::to_string(bytes_.size()) + " bytes, read up to " +
                std::to_string(at_) + ")");
  }

 private:
  const char* Take(size_t n) {
    if (n > bytes_.size() - at_) Fail();
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::string& bytes_;
  std::string what_;
  size_t at_{0};
};

}  // namespace

std::string EncodeReport(const Report& report) {
  std::string out;
  PutInt(out, report.want);
  PutInt(out, static_cast<std::int64_t>(report.finished.size()));
  for (const FinishedCase& f : report.finished) {
    PutInt(out, f.record.id);
    PutInt(out, static_cast<std::int64_t>(f.record.status));
    PutText(out, f.record.row);
    PutText(out, f.record.timing);
    PutReal(out, f.case_s);
  }
  return out;
}

Report DecodeReport(const std::string& bytes, int from) {
  Reader in(bytes, "the report of rank " + std::to_string(from));
  Report report;
  report.want = in.Int();
  const std::int64_t n = in.Int();
  if (report.want < 0 || n < 0) in.Fail();
  for (std::int64_t k = 0; k < n; ++k) {
    FinishedCase f;
    f.record.id = in.Int();
    const std::int64_t status = in.Int();
    if (status < 0 || status >= kCaseStatusCount) in.Fail();
    f.record.status = static_cast<CaseStatus>(status);
    f.record.row = in.Text();
    f.record.timing = in.Text();
    f.case_s = in.Real();
    report.finished.push_back(std::move(f));
  }
  if (!in.at_end()) in.Fail();
  return report;
}

std::string EncodeIds(const std::vector<long>& ids) {
  std::string out;
  for (long id : ids) PutInt(out, id);
  return out;
}

std::vector<long> DecodeIds(const std::string& bytes) {
  Reader in(bytes, "rank 0's case ids");
  if (bytes.size() % sizeof(std::int64_t) != 0) in.Fail();
  std::vector<long> ids;
  while (!in.at_end()) ids.push_back(static_cast<long>(in.Int()));
  return ids;
}

}  // namespace blockwork::studies::mpi::internal
