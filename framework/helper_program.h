// Helper programs (Graphviz's `dot`, gnuplot) run by a program that writes
// a run directory, and the SIGINT/SIGTERM handling around them, shared by
// examples/paper_reproduction and `blockwork run` (docs/hardening.md, "Run
// directories", "Signals").
//
// SIGINT and SIGTERM end the program with 128 + the signal after removing
// every temporary file in progress (RemovePendingTemporaries: unlink(2)
// only, async-signal-safe), once the program has called
// InstallTerminationHandlers; the run folder then has no completion marker,
// so it does not pass for complete. A signal that was ignored when the
// program started (nohup, a background job of a non-interactive shell)
// stays ignored. While a helper runs, the two signals are blocked and taken
// by RunHelperProgram, which stops the helper, removes its output and exits
// the same way (no shell: std::system would ignore SIGINT while it waits).
// The library itself installs no handler: a program chooses to.
#pragma once

#include <signal.h>

#include <functional>
#include <string>
#include <vector>

namespace blockwork {

/// Installs the SIGINT and SIGTERM handlers described above (sigaction),
/// for each signal that is not ignored. Call once, early in main.
void InstallTerminationHandlers();

/// Blocks the handled signals for a short step that must not be cut (moving
/// finished files into place); one that arrives meanwhile is delivered, and
/// ends the program, when the step is over. Nothing without
/// InstallTerminationHandlers.
class TerminationSignalsBlocked {
 public:
  /// Blocks SIGINT and SIGTERM if InstallTerminationHandlers took them over.
  TerminationSignalsBlocked();
  /// Restores the caller's signal mask.
  ~TerminationSignalsBlocked();
  TerminationSignalsBlocked(const TerminationSignalsBlocked&) = delete;
  TerminationSignalsBlocked& operator=(const TerminationSignalsBlocked&) = delete;

 private:
  sigset_t old_;  // the caller's mask
};

/// The full path of program `name` on $PATH, or "" when there is none.
std::string FindProgram(const std::string& name);

/// `path` as a helper program's argument, never read as an option ("./-x" for "-x").
std::string ProgramArgument(const std::string& path);

/// Runs `program` (a full path) with `args` in folder `cwd` ("": this one),
/// stdin from /dev/null and the handled signals at their defaults, and
/// returns its exit status (-1 if it could not run or did not exit
/// normally). A SIGINT or SIGTERM that arrives meanwhile (or is pending,
/// blocked by the caller) stops the helper (SIGTERM, then SIGKILL after
/// 2 s), calls `on_interrupt` (remove the helper's output), removes the
/// pending temporaries and exits with 128 + the signal. The signal mask is
/// the caller's again on return.
int RunHelperProgram(const std::string& program, const std::vector<std::string>& args, const std::string& cwd,
                     const std::function<void()>& on_interrupt = nullptr);

/// Makes `svg_file` from the DOT file `dot_file` with `dot` (a full path):
/// dot writes a registered temporary beside the target (PendingTemporary,
/// removed on a signal), renamed into place when dot succeeded. Returns
/// dot's exit status (0: written; otherwise nothing is).
int WriteSvgWithDot(const std::string& dot, const std::string& dot_file, const std::string& svg_file);

/// What MakeFiguresWithGnuplot did.
struct GnuplotFigures {
  int exit_status{0};                 ///< gnuplot's; -1 when it could not run or did not exit normally
  std::vector<std::string> names;     ///< the PNG and SVG files moved into the folder, sorted
  std::vector<std::string> problems;  ///< figures that could not be moved, each with the reason
};

/// Runs `gnuplot` (a full path) with `args` in a new folder of its own
/// ("<folder>/.tmp.<pid>.XXXXXX", its working directory, so scripts write
/// with plain names), then renames each PNG and SVG it made into `folder`
/// (created if needed) and removes its folder. When gnuplot fails no figure
/// is kept (a failed script may leave half-written files). From the new
/// folder to the last rename the handled signals are blocked: while gnuplot
/// runs RunHelperProgram takes them (and removes the folder). Throws
/// blockwork::Error when a folder cannot be made.
GnuplotFigures MakeFiguresWithGnuplot(const std::string& gnuplot, const std::vector<std::string>& args,
                                      const std::string& folder);

/// `text` as a gnuplot single-quoted string ('' stands for one quote).
std::string GnuplotString(const std::string& text);

}  // namespace blockwork
