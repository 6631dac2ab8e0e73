#include <blockwork/framework/atomic_file.h>

#include <blockwork/framework/types.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace blockwork {

namespace fs = std::filesystem;

namespace {

std::string Reason(int err) { return std::string(" (") + std::strerror(err) + ")"; }

bool IsBlank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

// ---- the registry of temporaries in progress ------------------------------------
//
// One word per slot: a generation count (upper bits) and a state (low two
// bits). A writer claims a free slot (kFilling: the signal handler skips
// it), copies its path, then publishes it (kRegistered). The handler takes
// a registered slot (kTaken), unlinks the path and frees the slot. A
// writer's handle carries the generation, so unregistering a slot that the
// handler has taken (or freed and someone else has claimed again) changes
// nothing. Only lock-free atomics: safe in a signal handler.
enum : unsigned { kFree = 0, kFilling = 1, kRegistered = 2, kTaken = 3 };

struct Slot {
  std::atomic<unsigned> word{0};
  char path[kMaxPendingTemporaryPath];
};
static_assert(std::atomic<unsigned>::is_always_lock_free, "the registry must be async-signal-safe");

Slot g_slots[kMaxPendingTemporaries];

constexpr unsigned State(unsigned word) { return word & 3u; }
constexpr unsigned Word(unsigned generation, unsigned state) { return (generation << 2) | state; }

struct Handle {
  int index{-1};
  unsigned generation{0};
};

// Registers `path` (as an absolute path, so a later chdir does not matter);
// an invalid handle when every slot is busy or the path is too long.
Handle Register(const std::string& path) noexcept {
  std::error_code ec;
  std::string absolute = fs::absolute(path, ec).string();
  if (ec) absolute = path;
  if (absolute.size() >= static_cast<size_t>(kMaxPendingTemporaryPath)) return {};
  for (int i = 0; i < kMaxPendingTemporaries; ++i) {
    unsigned word = g_slots[i].word.load(std::memory_order_relaxed);
    if (State(word) != kFree) continue;
    const unsigned generation = (word >> 2) + 1;
    if (!g_slots[i].word.compare_exchange_strong(word, Word(generation, kFilling), std::memory_order_acquire))
      continue;
    std::memcpy(g_slots[i].path, absolute.c_str(), absolute.size() + 1);
    g_slots[i].word.store(Word(generation, kRegistered), std::memory_order_release);
    return {i, generation};
  }
  return {};
}

void Unregister(Handle& h) noexcept {
  if (h.index < 0) return;
  unsigned expected = Word(h.generation, kRegistered);
  g_slots[h.index].word.compare_exchange_strong(expected, Word(h.generation, kFree), std::memory_order_acq_rel);
  h = {};
}

// Creates a new, empty temporary file for `target` in its folder, registered;
// returns its descriptor and sets `tmp` and `slot`. Throws naming `head`.
int CreateTemporary(const fs::path& target, const std::string& head, std::string& tmp, Handle& slot) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // The pid and a random number name it; O_EXCL makes sure no other writer
  // has the same one (else try another), and the mode 0666 lets the umask
  // decide as for any new file. It is registered before it exists: a signal
  // between open and registration could not remove it otherwise (unlinking
  // a name that does not exist yet is harmless, and a name carrying this
  // process's id is no other live process's).
  std::random_device random;
  int fd = -1;
  int err = 0;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    tmp = (folder / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(random())))
              .string();
    slot = Register(tmp);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) break;
    err = errno;
    Unregister(slot);
    if (err != EEXIST) break;
  }
  if (fd < 0) throw Error(head + "cannot create a file in folder '" + folder.string() + "'" + Reason(err));
  return fd;
}

// The checks every path gets before anything is written.
void CheckPath(const std::string& path, const std::string& who, const std::string& head) {
  if (path.empty()) throw Error(who + ": empty path");
  if (IsBlank(path)) throw Error(who + ": blank path '" + path + "'");
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..") throw Error(head + "the path names a folder, not a file");
}

}  // namespace

void RemovePendingTemporaries() noexcept {
  for (Slot& s : g_slots) {
    unsigned word = s.word.load(std::memory_order_acquire);
    if (State(word) != kRegistered) continue;
    if (!s.word.compare_exchange_strong(word, Word(word >> 2, kTaken), std::memory_order_acq_rel)) continue;
    ::unlink(s.path);
    s.word.store(Word(word >> 2, kFree), std::memory_order_release);
  }
}

void WriteFileAtomically(const std::string& path, const std::string& text, const std::string& who) {
  const std::string head = who + ": cannot write '" + path + "': ";
  CheckPath(path, who, head);
  std::string tmp;
  Handle slot;
  int fd = CreateTemporary(fs::path(path), head, tmp, slot);
  auto fail = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    Unregister(slot);
    throw Error(head + what + Reason(err));
  };
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("writing '" + tmp + "' failed", n < 0 ? errno : EIO);
    done += static_cast<size_t>(n);
  }
  const int closed = ::close(fd);
  fd = -1;  // closed either way
  if (closed != 0) fail("writing '" + tmp + "' failed", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename from '" + tmp + "' failed", errno);
  Unregister(slot);
}

// ---- PendingTemporary -------------------------------------------------------------

PendingTemporary::PendingTemporary(const std::string& target, const std::string& who)
    : target_(target), who_(who) {
  const std::string head = who + ": cannot write '" + target + "': ";
  CheckPath(target, who, head);
  Handle slot;
  const int fd = CreateTemporary(fs::path(target), head, path_, slot);
  ::close(fd);
  slot_ = slot.index;
  generation_ = slot.generation;
}

PendingTemporary::~PendingTemporary() {
  if (!committed_) ::unlink(path_.c_str());
  Handle slot{slot_, generation_};
  Unregister(slot);
}

void PendingTemporary::Commit() {
  if (committed_) return;
  if (std::rename(path_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    throw Error(who_ + ": cannot write '" + target_ + "': rename from '" + path_ + "' failed" + Reason(err));
  }
  committed_ = true;
  Handle slot{slot_, generation_};
  Unregister(slot);
  slot_ = -1;
}

}  // namespace blockwork
