// The progress bars of `blockwork run` and `blockwork sweep`: one line on a
// terminal, redrawn in place, with the simulated time and the steps (a run)
// or the cases done and failed (a study), and the estimated time left.
#pragma once

#include <blockwork/io/run.h>
#include <blockwork/studies/run_study.h>

#include <string>

namespace blockwork::tools {

/// The bar's text for `p`, `width` characters of bar:
/// "t = 1.25 / 10 s [###-------------]  12%  340 steps  ETA 3 s".
/// The ETA assumes the rest of the run goes at the pace so far; "ETA ?"
/// before any time has passed.
std::string FormatProgress(const io::RunProgress& p, int width = 24);

/// A study's bar, `width` characters of bar:
/// "cases 12 / 75 [###-------------]  16%  1 failed  ETA 40 s".
/// The ETA assumes the remaining cases go at the pace of those run so far
/// in this run (a resumed journal's cases are done, not timed).
std::string FormatStudyProgress(const studies::StudyProgress& p, int width = 24);

/// Draws FormatProgress on stderr (carriage return, line erased after it)
/// when stderr is a terminal; nothing otherwise (a pipe or a file gets no
/// progress output).
class ProgressBar {
 public:
  ProgressBar();
  /// True when stderr is a terminal (isatty).
  bool enabled() const { return enabled_; }
  /// Redraws the line.
  void Show(const io::RunProgress& p);
  /// Redraws the line with a study's progress.
  void Show(const studies::StudyProgress& p);
  /// Erases the line, if one was drawn.
  void Clear();

 private:
  void Draw(const std::string& line);
  bool enabled_{false};
  bool drawn_{false};
};

}  // namespace blockwork::tools
