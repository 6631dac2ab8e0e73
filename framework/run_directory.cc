#include <blockwork/framework/run_directory.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/types.h>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace blockwork {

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

// The folders a run may write: `root` and each of the layout's folders.
std::vector<fs::path> RunFolders(const fs::path& root, const RunDirectoryLayout& layout) {
  std::vector<fs::path> folders = {root};
  for (const std::string& name : layout.folders) folders.push_back(root / name);
  return folders;
}

bool IsRunFile(const std::string& name, const RunDirectoryLayout& layout) {
  return std::find(layout.files.begin(), layout.files.end(), name) != layout.files.end();
}

bool IsFigure(const fs::path& p, const RunDirectoryLayout& layout) {
  return layout.is_figure && layout.is_figure(p.filename().string());
}

bool IsInside(const std::string& relative) {
  const fs::path p(relative);
  if (relative.empty() || p.is_absolute()) return false;
  for (const fs::path& part : p)
    if (part.empty() || part == "." || part == "..") return false;
  return true;
}

// No quote, backslash or control character: written into JSON as it is.
bool IsPlain(const std::string& text) {
  return text.find_first_of("\"\\") == std::string::npos &&
         std::none_of(text.begin(), text.end(), [](unsigned char c) { return c < 0x20; });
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

bool IsTemporary(const std::string& name, const RunDirectoryLayout& layout) {
  return TemporaryPid(name) > 0 ||
         std::find(layout.old_temporaries.begin(), layout.old_temporaries.end(), name) != layout.old_temporaries.end();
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

void ClearRunDirectory(const std::string& dir, const RunDirectoryLayout& layout) {
  const fs::path root(dir);
  const Marker old = ReadMarker(root);
  // The marker first: from here on the folder is not a complete run.
  RemoveOrThrow(root / kRunMarker);
  for (const MarkerEntry& f : old.files)
    if (IsInside(f.path)) RemoveOrThrow(root / f.path);
  std::error_code ec;
  for (const fs::path& folder : RunFolders(root, layout)) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const std::string& name : layout.files) RemoveOrThrow(folder / name);
    for (const fs::path& where : {folder, folder / "figures"}) {
      if (!fs::is_directory(where, ec)) continue;
      std::vector<fs::directory_entry> entries;
      for (const auto& e : fs::directory_iterator(where, ec)) entries.push_back(e);
      for (const auto& e : entries) {
        const std::string name = e.path().filename().string();
        const long pid = TemporaryPid(name);
        // Temporaries of a process that is gone (a live one's are its own).
        if ((pid > 0 && ProcessIsGone(pid)) || (pid == 0 && IsTemporary(name, layout)))
          RemoveOrThrow(e.path(), e.is_directory(ec));
        else if (where != folder && IsFigure(e.path(), layout) && e.is_regular_file(ec))
          RemoveOrThrow(e.path());
      }
    }
    fs::remove(folder / "figures", ec);     // when empty
    if (folder != root) fs::remove(folder, ec);  // an emptied variant folder
  }
}

void WriteRunMarker(const std::string& dir, const std::string& run_id, const std::string& program,
                    const std::vector<std::string>& files, const std::string& status) {
  const fs::path root(dir);
  const std::string when = UtcNow("%Y-%m-%dT%H:%M:%SZ");
  // The marker is read back by ReadMarker, which takes the values as they
  // stand: the id, program and status must be plain text.
  for (const std::string* value : {&run_id, &program, &status})
    if (!IsPlain(*value)) throw Error("run marker: '" + *value + "' has a quote, a backslash or a control character");
  std::ostringstream j;
  j << "{\n  \"run_id\": \"" << run_id << "\",\n  \"program\": \"" << program << "\",\n";
  if (!status.empty()) j << "  \"status\": \"" << status << "\",\n";
  j << "  \"finished\": \"" << when << "\",\n  \"files\": [";
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string& f = files[i];
    if (!IsInside(f) || !IsPlain(f))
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

std::string CheckRunDirectory(const std::string& dir, const RunDirectoryLayout& layout) {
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
  for (const fs::path& folder : RunFolders(root, layout)) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const fs::path& where : {folder, folder / "figures"}) {
      if (!fs::is_directory(where, ec)) continue;
      for (const auto& e : fs::directory_iterator(where, ec)) {
        const std::string name = e.path().filename().string();
        const std::string rel = fs::relative(e.path(), root, ec).string();
        if (IsTemporary(name, layout)) return "'" + rel + "' is a temporary file (of a run in progress, or one that was killed)";
        const bool written_by_a_run =
            (where == folder && IsRunFile(name, layout)) || (where != folder && IsFigure(e.path(), layout));
        if (written_by_a_run && listed.count(rel) == 0)
          return "'" + rel + "' is not listed in '" + kRunMarker + "' of " + run + " (left by another run?)";
      }
    }
  }
  return "";
}

void CreateFolders(const std::string& path) {
  auto fail = [](const std::string& folder, int err) {
    throw Error("cannot create folder '" + folder + "' (" + std::strerror(err) + ")");
  };
  std::string p;
  std::stringstream ss(path);
  std::string part;
  if (!path.empty() && path[0] == '/') p = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    p += part;
    // An existing non-folder in the middle makes the next mkdir fail (ENOTDIR).
    if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST) fail(p, errno);
    p += "/";
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path, errno);
  if (!S_ISDIR(st.st_mode)) fail(path, EEXIST);
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace blockwork
