#include <blockwork/framework/helper_program.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/run_directory.h>
#include <blockwork/framework/types.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace blockwork {

namespace fs = std::filesystem;

namespace {

// The signals the handler took over (the others keep their disposition).
// Process-wide by nature, like the dispositions themselves; empty until
// InstallTerminationHandlers.
sigset_t g_handled = [] {
  sigset_t s;
  sigemptyset(&s);
  return s;
}();

extern "C" void OnTerminationSignal(int sig) {
  RemovePendingTemporaries();
  ::_exit(128 + sig);
}

}  // namespace

void InstallTerminationHandlers() {
  sigemptyset(&g_handled);
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = OnTerminationSignal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);  // one handler at a time
    sigaddset(&sa.sa_mask, SIGTERM);
    if (::sigaction(sig, &sa, nullptr) == 0) sigaddset(&g_handled, sig);
  }
}

TerminationSignalsBlocked::TerminationSignalsBlocked() { ::sigprocmask(SIG_BLOCK, &g_handled, &old_); }
TerminationSignalsBlocked::~TerminationSignalsBlocked() { ::sigprocmask(SIG_SETMASK, &old_, nullptr); }

std::string FindProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

std::string ProgramArgument(const std::string& path) { return !path.empty() && path[0] == '-' ? "./" + path : path; }

int RunHelperProgram(const std::string& program, const std::vector<std::string>& args, const std::string& cwd,
                     const std::function<void()>& on_interrupt) {
  std::vector<std::string> all = {program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  sigset_t old;
  ::sigprocmask(SIG_BLOCK, &g_handled, &old);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child: the signals this program handles at their defaults and
    // not blocked (the caller may block them), stdin from /dev/null.
    sigset_t mask = old;
    for (int sig : {SIGINT, SIGTERM})
      if (sigismember(&g_handled, sig)) {
        ::signal(sig, SIG_DFL);
        sigdelset(&mask, sig);
      }
    ::sigprocmask(SIG_SETMASK, &mask, nullptr);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  bool done = pid < 0;
  while (!done) {
    const timespec tick{0, 20 * 1000 * 1000};
    siginfo_t info{};
    const int sig = ::sigtimedwait(&g_handled, &info, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      ::kill(pid, SIGTERM);
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > give_up) {
          ::kill(pid, SIGKILL);
          ::waitpid(pid, &status, 0);
          break;
        }
        const timespec pause{0, 5 * 1000 * 1000};
        ::nanosleep(&pause, nullptr);
      }
      if (on_interrupt) on_interrupt();
      RemovePendingTemporaries();
      ::_exit(128 + sig);
    }
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    done = r == pid || (r < 0 && errno != EINTR);
  }
  ::sigprocmask(SIG_SETMASK, &old, nullptr);
  if (pid < 0 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

int WriteSvgWithDot(const std::string& dot, const std::string& dot_file, const std::string& svg_file) {
  PendingTemporary svg(svg_file, "dot");
  const int rc = RunHelperProgram(dot, {"-Tsvg", "-o", ProgramArgument(svg.path()), ProgramArgument(dot_file)}, "");
  if (rc == 0) svg.Commit();
  return rc;
}

GnuplotFigures MakeFiguresWithGnuplot(const std::string& gnuplot, const std::vector<std::string>& args,
                                      const std::string& folder) {
  GnuplotFigures out;
  CreateFolders(folder);
  // From the new folder to the last move, SIGINT/SIGTERM are blocked: while
  // gnuplot runs RunHelperProgram takes them (and removes the folder), after
  // that they end the program once the folder is gone.
  const TerminationSignalsBlocked hold;
  std::string made = folder + "/.tmp." + std::to_string(::getpid()) + ".XXXXXX";
  if (::mkdtemp(made.data()) == nullptr)
    throw Error("cannot create a folder in '" + folder + "' (" + std::strerror(errno) + ")");
  const std::string tmp = made;
  auto remove_tmp = [tmp] {
    std::error_code ec;
    fs::remove_all(tmp, ec);
  };
  out.exit_status = RunHelperProgram(gnuplot, args, tmp, remove_tmp);
  if (out.exit_status != 0) {
    remove_tmp();
    return out;
  }
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(tmp, ec))
    if (e.is_regular_file() && (e.path().extension() == ".png" || e.path().extension() == ".svg"))
      names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    fs::rename(fs::path(tmp) / name, fs::path(folder) / name, ec);
    if (ec) {
      out.problems.push_back("moving " + name + " out of " + tmp + " failed (" + ec.message() + ")");
      continue;
    }
    out.names.push_back(name);
  }
  remove_tmp();
  return out;
}

std::string GnuplotString(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace blockwork
