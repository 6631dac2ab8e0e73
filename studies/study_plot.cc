// Figures of a study's results: see study_plot.h.
#include <blockwork/studies/study_plot.h>

namespace blockwork::studies {

std::vector<std::string> PlotStudy(const StudyFile&, const StudyLayout&, const std::string&, const std::string&,
                                   std::ostream*) {
  throw Error("--plot: the study figures are not written yet");
}

}  // namespace blockwork::studies
