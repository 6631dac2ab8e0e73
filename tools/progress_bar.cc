#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace blockwork::tools {

namespace {

// "ETA 3 s", or "ETA ?" when nothing is known yet.
std::string Eta(bool known, double seconds) {
  if (!known) return "ETA ?";
  char e[32];
  std::snprintf(e, sizeof e, "ETA %.0f s", std::ceil(seconds));
  return e;
}

}  // namespace

std::string FormatProgress(const io::RunProgress& p, int width) {
  const double fraction = p.t_final > 0 ? std::clamp(p.t / p.t_final, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * width));
  char head[96];
  std::snprintf(head, sizeof head, "t = %.4g / %.4g s [", p.t, p.t_final);
  std::string s = head;
  s += std::string(filled, '#') + std::string(width - filled, '-');
  char tail[96];
  std::snprintf(tail, sizeof tail, "] %3d%%  %ld steps  ", static_cast<int>(std::floor(100 * fraction)), p.steps);
  s += tail;
  return s + Eta(fraction > 0 && p.wall_s > 0, p.wall_s * (1 - fraction) / std::max(fraction, 1e-300));
}

std::string FormatStudyProgress(const studies::StudyProgress& p, int width) {
  const double fraction = p.total > 0 ? std::clamp(static_cast<double>(p.done) / static_cast<double>(p.total), 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * width));
  char head[96];
  std::snprintf(head, sizeof head, "cases %ld / %ld [", p.done, p.total);
  std::string s = head;
  s += std::string(filled, '#') + std::string(width - filled, '-');
  char tail[96];
  std::snprintf(tail, sizeof tail, "] %3d%%  %ld failed  ", static_cast<int>(std::floor(100 * fraction)), p.failed);
  s += tail;
  const long ran = p.done - p.resumed;
  return s + Eta(ran > 0 && p.wall_s > 0,
                 p.wall_s / static_cast<double>(std::max(ran, 1L)) * static_cast<double>(p.total - p.done));
}

ProgressBar::ProgressBar() : enabled_(::isatty(STDERR_FILENO) == 1) {}

void ProgressBar::Show(const io::RunProgress& p) {
  if (enabled_) Draw(FormatProgress(p));
}

void ProgressBar::Show(const studies::StudyProgress& p) {
  if (enabled_) Draw(FormatStudyProgress(p));
}

void ProgressBar::Draw(const std::string& line) {
  std::cerr << "\r" << line << "\033[K" << std::flush;
  drawn_ = true;
}

void ProgressBar::Clear() {
  if (!drawn_) return;
  std::cerr << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace blockwork::tools
