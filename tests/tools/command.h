// Running the built blockwork command as a user does (fork/exec; CMake
// passes its path as BLOCKWORK_PROGRAM), for the tests of tests/tools/.
#pragma once

#include "support/child_process.h"
#include "support/test_folders.h"

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace blockwork {

using Result = test::ProgramResult;

// Starts the program with `args` in folder `cwd` (test::StartProgram):
// stdout and stderr to files, not a terminal (no progress bar).
inline pid_t StartBlockwork(const std::filesystem::path& cwd, const std::vector<std::string>& args) {
  std::vector<std::string> all = {BLOCKWORK_PROGRAM};
  all.insert(all.end(), args.begin(), args.end());
  return test::StartProgram(cwd, all);
}

// Waits for the program StartBlockwork started in `cwd` and collects its output.
inline Result FinishBlockwork(const std::filesystem::path& cwd, pid_t pid) { return test::FinishProgram(cwd, pid); }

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
