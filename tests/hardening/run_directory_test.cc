// paper_reproduction's run directory, driven from outside as a user (or a
// batch system) would: the program is started with fork/exec, and this
// driver sends SIGINT or SIGTERM itself with kill(2) at the moment that
// matters, seen with inotify. A run that is interrupted exits with
// 128 + the signal, leaves no temporary file, and its folder never passes
// for a complete run: the completion marker run.json is written last, and a
// new run removes the previous run's marker and files before it writes
// anything.
//
// The program is $BLOCKWORK_PAPER_REPRODUCTION, else
// <build>/examples/paper_reproduction; the tests are skipped without it
// (builds with examples off).
#include "support/test_folders.h"
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using Clock = std::chrono::steady_clock;

std::string Program() {
  if (const char* p = std::getenv("BLOCKWORK_PAPER_REPRODUCTION")) return p;
  return std::string(BLOCKWORK_BINARY_DIR) + "/examples/paper_reproduction";
}

#define REQUIRE_PROGRAM()                                                                              \
  do {                                                                                                 \
    if (::access(Program().c_str(), X_OK) != 0)                                                        \
      GTEST_SKIP() << Program() << " is not built (set BLOCKWORK_PAPER_REPRODUCTION to run these tests)"; \
  } while (0)

// <build>/hardening_run_directory/<test>/: out/ is the run directory, log.txt
// the program's stdout and stderr (outside the run directory).
struct Workspace {
  fs::path root, out, log;
  explicit Workspace(const std::string& name) {
    root = blockwork::test::FreshFolder("hardening_run_directory", name);
    out = root / "out";
    log = root / "log.txt";
    fs::create_directories(out);
  }
};

struct Exit {
  bool exited{false}, signaled{false}, timed_out{false};
  int code{-1}, signal{0};
  std::string Describe() const {
    if (timed_out) return "timed out (killed)";
    if (exited) return "exit status " + std::to_string(code);
    if (signaled) return std::string("killed by signal ") + ::strsignal(signal);
    return "unknown";
  }
};

// Starts the program with `args` (stdin /dev/null, stdout and stderr to
// `log`), with the default disposition and no mask for every signal.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {Program()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits at most `seconds` for `pid` to end; kills it (SIGKILL) after that.
Exit WaitFor(pid_t pid, double seconds) {
  Exit e;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (Clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      e.timed_out = true;
      return e;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  e.exited = WIFEXITED(status);
  e.code = e.exited ? WEXITSTATUS(status) : -1;
  e.signaled = WIFSIGNALED(status);
  e.signal = e.signaled ? WTERMSIG(status) : 0;
  return e;
}

bool Running(pid_t pid) {
  siginfo_t info{};
  // WNOWAIT: look without reaping, so WaitFor still gets the status.
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == 0;
}

// inotify on one folder: the names created or renamed into it, as they happen.
class Watcher {
 public:
  explicit Watcher(const fs::path& folder) {
    fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd_ >= 0) ::inotify_add_watch(fd_, folder.c_str(), IN_CREATE | IN_MOVED_TO);
  }
  ~Watcher() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }

  // The first name (event `mask`) that satisfies `want`, within `seconds`
  // and while `pid` runs; "" otherwise.
  std::string WaitFor(uint32_t mask, const std::function<bool(const std::string&)>& want, double seconds, pid_t pid) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    alignas(inotify_event) char buf[64 * 1024];
    while (Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) > 0) {
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        for (ssize_t at = 0; at < n;) {
          const auto* ev = reinterpret_cast<const inotify_event*>(buf + at);
          at += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
          if ((ev->mask & mask) && ev->len > 0 && want(ev->name)) return ev->name;
        }
        continue;
      }
      if (!Running(pid)) return "";
    }
    return "";
  }

 private:
  int fd_{-1};
};

// Every file in the tree whose name marks a temporary (".tmp").
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) found.push_back(e.path().string());
  return found;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The value of "key": "..." in a JSON text ("" if absent).
std::string JsonString(const std::string& json, const std::string& key) {
  const std::string open = "\"" + key + "\": \"";
  const size_t at = json.find(open);
  if (at == std::string::npos) return "";
  const size_t begin = at + open.size(), end = json.find('"', begin);
  return end == std::string::npos ? "" : json.substr(begin, end - begin);
}

// The marker's entries, one a line: {"path": "P", "size": N, "sha256": "H"}.
struct Listed {
  std::string path, size, sha256;
};
std::vector<Listed> ListedFiles(const std::string& marker) {
  std::vector<Listed> out;
  std::istringstream lines(marker);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("{\"path\": ") == std::string::npos) continue;
    Listed l;
    l.path = JsonString(line, "path");
    l.sha256 = JsonString(line, "sha256");
    const size_t at = line.find("\"size\": ");
    if (at != std::string::npos) l.size = line.substr(at + 8, line.find(',', at) - at - 8);
    out.push_back(l);
  }
  return out;
}

// Runs the program (`args` after --out) into a fresh folder, sends `sig`
// as soon as an entry named `prefix`... is created in `watched` (relative to
// the run folder; made beforehand, with a file in it so that the new run's
// clearing keeps it), and checks what is left.
void Interrupt(int sig, const std::string& name, const std::vector<std::string>& args, const std::string& watched,
               const std::string& prefix) {
  const Workspace w(name);
  if (!watched.empty()) {
    fs::create_directories(w.out / watched);
    std::ofstream(w.out / watched / "README") << "a user's file: kept\n";
  }
  Watcher watch(w.out / watched);
  ASSERT_TRUE(watch.ok()) << "inotify: " << std::strerror(errno);
  std::vector<std::string> all = {"--out", w.out.string()};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = Spawn(all, w.log);
  ASSERT_GT(pid, 0);
  const std::string temp =
      watch.WaitFor(IN_CREATE, [&](const std::string& n) { return StartsWith(n, prefix); }, 300, pid);
  if (temp.empty()) {
    const Exit e = WaitFor(pid, 1);
    FAIL() << "no " << prefix << "* appeared in " << (w.out / watched) << " (" << e.Describe() << "); log:\n"
           << blockwork::test::ReadFileText(w.log);
  }
  ASSERT_EQ(::kill(pid, sig), 0);
  const bool still_there = fs::exists(w.out / watched / temp);
  const Exit e = WaitFor(pid, 60);
  std::cout << "[ note ] " << temp << (still_there ? " still existed" : " was already gone")
            << " right after kill(); " << e.Describe() << "\n";
  EXPECT_TRUE(e.exited && e.code == 128 + sig)
      << "expected exit status " << 128 + sig << ", got: " << e.Describe() << "; log:\n" << blockwork::test::ReadFileText(w.log);
  EXPECT_THAT(Temporaries(w.out), IsEmpty());
  EXPECT_FALSE(fs::exists(w.out / "run.json")) << "an interrupted run has a completion marker";
  if (!watched.empty()) {
    EXPECT_TRUE(fs::exists(w.out / watched / "README"));
  }
}

// 30 s of simulated time: a 23 MB trace, written in some ten milliseconds
// (inotify reports the temporary file at once).
const std::vector<std::string> kLongRun = {"--no-figures", "--t-final", "30"};

TEST(RunDirectory, SigintDuringTheTraceWriteLeavesNoTemporaryAndNoMarker) {
  REQUIRE_PROGRAM();
  Interrupt(SIGINT, "sigint_trace_write", kLongRun, "", ".trace.csv.tmp.");
}

TEST(RunDirectory, SigtermDuringTheTraceWriteLeavesNoTemporaryAndNoMarker) {
  REQUIRE_PROGRAM();
  Interrupt(SIGTERM, "sigterm_trace_write", kLongRun, "", ".trace.csv.tmp.");
}

TEST(RunDirectory, SigintWhileDotRunsLeavesNoTemporary) {
  REQUIRE_PROGRAM();
  if (std::system("command -v dot > /dev/null 2>&1") != 0) GTEST_SKIP() << "the `dot` program is not installed";
  // dot writes into a registered temporary beside diagram.svg.
  Interrupt(SIGINT, "sigint_dot", {"--no-figures", "--t-final", "0.05"}, "", ".diagram.svg.tmp.");
}

TEST(RunDirectory, SigtermWhileGnuplotRunsLeavesNoTemporaryFolder) {
  REQUIRE_PROGRAM();
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  // gnuplot draws into a folder of its own, figures/.tmp.<pid>.<random>.
  Interrupt(SIGTERM, "sigterm_gnuplot", {"--t-final", "0.05"}, "figures", ".tmp.");
}

TEST(RunDirectory, SecondRunKilledWhileSimulatingLeavesNothingOfTheFirstThatSaysCompleted) {
  REQUIRE_PROGRAM();
  const Workspace w("second_run_killed");
  Exit e = WaitFor(Spawn({"--out", w.out.string(), "--no-figures", "--t-final", "0.05"}, w.log), 120);
  ASSERT_TRUE(e.exited && e.code == 0) << e.Describe() << "; log:\n" << blockwork::test::ReadFileText(w.log);
  ASSERT_THAT(blockwork::test::ReadFileText(w.out / "metrics.json"), HasSubstr("\"status\": \"completed\""));

  // The second run: its diagram files are written before it simulates (for
  // a long time); it is killed once the last of them is in place.
  Watcher watch(w.out);
  ASSERT_TRUE(watch.ok()) << "inotify: " << std::strerror(errno);
  const bool have_dot = std::system("command -v dot > /dev/null 2>&1") == 0;
  const std::string last_view = have_dot ? "diagram_overview.svg" : "diagram_overview.dot";
  const pid_t pid = Spawn({"--out", w.out.string(), "--no-figures", "--t-final", "100000"}, w.log);
  ASSERT_GT(pid, 0);
  const std::string seen =
      watch.WaitFor(IN_MOVED_TO, [&](const std::string& n) { return n == last_view; }, 300, pid);
  if (seen.empty()) {
    e = WaitFor(pid, 1);
    FAIL() << "the second run wrote no " << last_view << " (" << e.Describe() << "); log:\n" << blockwork::test::ReadFileText(w.log);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into the simulation
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  e = WaitFor(pid, 60);
  EXPECT_TRUE(e.exited && e.code == 128 + SIGTERM)
      << "expected exit status " << 128 + SIGTERM << ", got: " << e.Describe() << "; log:\n" << blockwork::test::ReadFileText(w.log);
  EXPECT_TRUE(fs::exists(w.out / "diagram.dot"));
  // Nothing of the first run beside the second run's diagram files, least of
  // all its metrics saying "completed", and no completion marker.
  for (const char* old : {"metrics.json", "metrics.md", "trace.csv", "run.json"})
    EXPECT_FALSE(fs::exists(w.out / old)) << old << " is left in a folder whose run was killed:\n"
                                          << blockwork::test::ReadFileText(w.out / old).substr(0, 300);
  EXPECT_THAT(Temporaries(w.out), IsEmpty());
}

TEST(RunDirectory, CompleteRunHasAMarkerNamingItsIdAndEveryFile) {
  REQUIRE_PROGRAM();
  const Workspace w("complete_run");
  const Exit e = WaitFor(Spawn({"--out", w.out.string(), "--no-figures", "--t-final", "0.05"}, w.log), 120);
  ASSERT_TRUE(e.exited && e.code == 0) << e.Describe() << "; log:\n" << blockwork::test::ReadFileText(w.log);
  ASSERT_TRUE(fs::exists(w.out / "run.json")) << "no completion marker";
  const std::string marker = blockwork::test::ReadFileText(w.out / "run.json");
  const std::string id = JsonString(marker, "run_id");
  ASSERT_FALSE(id.empty()) << marker;
  EXPECT_EQ(JsonString(blockwork::test::ReadFileText(w.out / "metrics.json"), "run_id"), id);
  EXPECT_THAT(blockwork::test::ReadFileText(w.out / "metrics.md"), HasSubstr(id));
  EXPECT_THAT(blockwork::test::ReadFileText(w.log), HasSubstr(id));  // the id is printed
  // Every file of the folder but the marker is listed, with its size and
  // SHA-256 (checked with sha256sum when it is installed).
  const bool have_sha256sum = std::system("command -v sha256sum > /dev/null 2>&1") == 0;
  std::vector<std::string> listed;
  for (const Listed& entry : ListedFiles(marker)) {
    const std::string& path = entry.path;
    listed.push_back(path);
    const fs::path file = w.out / path;
    ASSERT_TRUE(fs::is_regular_file(file)) << path;
    EXPECT_EQ(std::to_string(fs::file_size(file)), entry.size) << path;
    EXPECT_EQ(entry.sha256.size(), 64u) << path;
    if (have_sha256sum) {
      const std::string sum = (w.root / "sum.txt").string();
      ASSERT_EQ(std::system(("sha256sum '" + file.string() + "' > '" + sum + "'").c_str()), 0);
      EXPECT_EQ(blockwork::test::ReadFileText(sum).substr(0, 64), entry.sha256) << path;
    }
  }
  std::vector<std::string> present;
  for (const auto& f : fs::recursive_directory_iterator(w.out))
    if (f.is_regular_file() && f.path().filename() != "run.json")
      present.push_back(fs::relative(f.path(), w.out).string());
  std::sort(present.begin(), present.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, present);
  EXPECT_THAT(listed, ::testing::Contains("trace.csv"));
  EXPECT_THAT(listed, ::testing::Contains("metrics.json"));
}

}  // namespace
