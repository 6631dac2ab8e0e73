// Running the built blockwork command as a user does (fork/exec; CMake
// passes its path as BLOCKWORK_PROGRAM), for the tests of tests/tools/.
#pragma once

#include "support/test_folders.h"

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace blockwork {

struct Result {
  int status{-1};  // the exit status, or -1 when not exited normally
  int signal{0};   // the signal that ended it, when not exited normally
  std::string out, err;
};

// Starts the program with `args` in folder `cwd`: stdin /dev/null, stdout
// and stderr to cwd/.stdout and cwd/.stderr (not a terminal: no progress bar).
inline pid_t StartBlockwork(const std::filesystem::path& cwd, const std::vector<std::string>& args) {
  const std::filesystem::path out = cwd / ".stdout", err = cwd / ".stderr";
  std::vector<std::string> all = {BLOCKWORK_PROGRAM};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0 || ::dup2(in, 0) < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0 ||
        ::chdir(cwd.c_str()) != 0)
      ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for the program StartBlockwork started in `cwd` and collects its output.
inline Result FinishBlockwork(const std::filesystem::path& cwd, pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  Result r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.out = test::ReadFileText(cwd / ".stdout");
  r.err = test::ReadFileText(cwd / ".stderr");
  std::filesystem::remove(cwd / ".stdout");
  std::filesystem::remove(cwd / ".stderr");
  return r;
}

// Runs the program to its end.
inline Result Blockwork(const std::filesystem::path& cwd, const std::vector<std::string>& args) {
  return FinishBlockwork(cwd, StartBlockwork(cwd, args));
}

// Runs the program with `args` in `cwd` with stderr (and stdin) on a new
// terminal, stdout to a file: returns what the terminal showed (in
// Result::err) and stdout (in Result::out).
inline Result BlockworkOnTerminal(const std::filesystem::path& cwd, const std::vector<std::string>& args) {
  const std::filesystem::path out = cwd / ".stdout";
  std::vector<std::string> all = {BLOCKWORK_PROGRAM};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || ::dup2(o, 1) < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Result r;
  if (pid < 0) return r;
  char buffer[4096];
  for (ssize_t n; (n = ::read(master, buffer, sizeof buffer)) > 0;) r.err.append(buffer, static_cast<std::size_t>(n));
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = test::ReadFileText(out);
  std::filesystem::remove(out);
  return r;
}

}  // namespace blockwork
