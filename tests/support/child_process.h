// Running a program as a user does, for the tests that check commands
// (tests/tools/, tests/studies_mpi/): fork/exec in a folder, stdin from
// /dev/null, stdout and stderr to files there, its own process group,
// killed whole when it outlives its time.
#pragma once

#include "support/test_folders.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace blockwork::test {

/// How a program ended and what it wrote.
struct ProgramResult {
  int status{-1};  ///< the exit status; -1 when it did not exit normally (or was killed at its time)
  int signal{0};   ///< the signal that ended it, when one did
  bool timed_out{false};  ///< killed after its time
  std::string out, err;   ///< what it wrote on stdout and stderr
};

/// Starts `args` (args[0] the program's path) in `cwd` with `env`
/// ("NAME=value") added to the environment; stdout and stderr go to
/// cwd/.stdout and cwd/.stderr. The child leads its own process group.
inline pid_t StartProgram(const std::filesystem::path& cwd, std::vector<std::string> args,
                          const std::vector<std::string>& env = {}) {
  const std::filesystem::path out = cwd / ".stdout", err = cwd / ".stderr";
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0 || ::dup2(in, 0) < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0 ||
        ::chdir(cwd.c_str()) != 0)
      ::_exit(126);
    for (const std::string& kv : env) ::putenv(const_cast<char*>(kv.c_str()));
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (pid > 0) ::setpgid(pid, pid);  // either side may run first
  return pid;
}

/// Waits for the program StartProgram started in `cwd`, at most
/// `timeout_s` (then its process group is killed), and collects its output.
inline ProgramResult FinishProgram(const std::filesystem::path& cwd, pid_t pid, int timeout_s = 300) {
  ProgramResult r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  while (pid > 0 && ::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.status = !r.timed_out && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.out = ReadFileText(cwd / ".stdout");
  r.err = ReadFileText(cwd / ".stderr");
  if (r.timed_out) r.err += "\n[killed after " + std::to_string(timeout_s) + " s]";
  std::filesystem::remove(cwd / ".stdout");
  std::filesystem::remove(cwd / ".stderr");
  return r;
}

/// StartProgram and FinishProgram.
inline ProgramResult RunProgram(const std::filesystem::path& cwd, const std::vector<std::string>& args,
                                const std::vector<std::string>& env = {}, int timeout_s = 300) {
  return FinishProgram(cwd, StartProgram(cwd, args, env), timeout_s);
}

}  // namespace blockwork::test
