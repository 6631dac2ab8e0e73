// The paper loop's closed-loop eigenvalues at t = 4 s of the nominal run
// (contact active), for the nominal wiring and for no_observer_slow_filter at
// the same operating point (docs/results.md, "Linearized about the contact
// phase"). Prints Markdown.
//
//   paper_linearization [time] [variant ...]
#include <blockwork/diagrams/paper_linearization.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

int main(int argc, char** argv) {
  using namespace blockwork;
  using namespace blockwork::diagrams;
  try {
    const double time = argc > 1 ? std::strtod(argv[1], nullptr) : 4.0;
    std::vector<std::string> variants;
    for (int i = 2; i < argc; ++i) variants.push_back(argv[i]);
    if (variants.empty()) variants = {"no_observer_slow_filter", "no_observer"};
    const std::vector<LoopLinearization> loops = LinearizePaperLoop(time, variants);
    for (const LoopLinearization& loop : loops) {
      std::printf("## %s at t = %g s (%d states)\n\n", loop.variant.c_str(), time,
                  static_cast<int>(loop.eigenvalues.size()));
      for (const std::string& s : loop.set_steady) std::printf("- set to its steady value: %s\n", s.c_str());
      for (const LinearizationWarning& w : loop.linearization.warnings)
        std::printf("- warning: %s (%s): %s\n", w.block_path.c_str(), w.port.c_str(), w.reason.c_str());
      std::printf("\n| # | eigenvalue | e-folding time | dominant states (|v_i| / max) |\n|---|---|---|---|\n");
      const int shown = std::min<int>(8, static_cast<int>(loop.eigenvalues.size()));
      for (int k = 0; k < shown; ++k) {
        const std::complex<double> l = loop.eigenvalues[k];
        std::string states;
        for (const std::string& s : DominantStates(loop, k, 0.3)) states += (states.empty() ? "" : ", ") + s;
        const double efold = l.real() != 0.0 ? 1.0 / std::abs(l.real()) : INFINITY;
        std::printf("| %d | %.6g %+.6gj | %s%.3g s | %s |\n", k, l.real(), l.imag(), l.real() > 0 ? "grows, " : "",
                    efold, states.c_str());
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paper_linearization: %s\n", e.what());
    return 1;
  }
  return 0;
}
