#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace blockwork::tools {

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
  if (fraction > 0 && p.wall_s > 0) {
    const double eta = p.wall_s * (1 - fraction) / fraction;
    char e[32];
    std::snprintf(e, sizeof e, "ETA %.0f s", std::ceil(eta));
    s += e;
  } else {
    s += "ETA ?";
  }
  return s;
}

ProgressBar::ProgressBar() : enabled_(::isatty(STDERR_FILENO) == 1) {}

void ProgressBar::Show(const io::RunProgress& p) {
  if (!enabled_) return;
  std::cerr << "\r" << FormatProgress(p) << "\033[K" << std::flush;
  drawn_ = true;
}

void ProgressBar::Clear() {
  if (!drawn_) return;
  std::cerr << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace blockwork::tools
