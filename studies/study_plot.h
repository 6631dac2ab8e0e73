// Figures of a study's results (`blockwork sweep --plot`), drawn by gnuplot
// into the output folder's figures/ before the completion marker is written,
// so run.json lists them (docs/studies.md, "Figures").
#pragma once

#include <blockwork/studies/run_study.h>

#include <ostream>
#include <string>
#include <vector>

namespace blockwork::studies {

/// Draws figures/<metric>.svg for each metric column of `results_csv` (the
/// text of results.csv, as StudyRecorder::Finish writes it) into `dir`:
/// against the first grid axis, one curve per combination of the other grid
/// axes' values; for a study without a grid, a histogram of the metric over
/// the cases. Returns the files written, relative to `dir`. When gnuplot is
/// not installed, writes nothing and says so on `notes` (may be nullptr).
/// Throws blockwork::Error when gnuplot fails.
std::vector<std::string> PlotStudy(const StudyFile& study, const StudyLayout& layout, const std::string& results_csv,
                                   const std::string& dir, std::ostream* notes);

}  // namespace blockwork::studies
