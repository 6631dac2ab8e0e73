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
/// text of results.csv, as StudyRecorder::Finish writes it) into `dir`,
/// and writes the numbers gnuplot reads as figures/<metric>.dat (']'
/// dropped and other characters but letters, digits, '_', '-', '.' made
/// '_': "lag_end[0]" -> lag_end_0), so that a user can plot them again:
///  - With grid axes: the metric against the first grid axis (log scale
///    when it is a `spacing: log` range; its values as tics), one curve per
///    combination of the other grid axes' values (legend
///    "lambda_r = 125, gamma_r = 0.05": the parameters' names, or their
///    paths when two share a name); with more than 12 curves and three or
///    more grid axes, one panel per value of the last axis. Each curve is
///    a block of the .dat (gnuplot's `index`) of rows "case x value", the
///    cells as results.csv has them; with `samples` > 1 the draws are
///    points, not lines.
///  - Without grid axes: a histogram of the metric over the cases (about
///    sqrt(n) bins, at most 50); the .dat holds the values ("case value")
///    and then the bins ("low high cases").
/// Cases not completed or stopped, and values that are not finite, are
/// left out and counted in the figure's title. A metric with nothing to
/// draw gets its .dat and a note, no figure. Returns the files written,
/// relative to `dir`. When gnuplot is not installed, writes nothing and
/// says so on `notes` (may be nullptr). Throws blockwork::Error when
/// `results_csv` is not the study's (its header, a row's cells, a grid
/// value that is not the case's) or when gnuplot fails.
std::vector<std::string> PlotStudy(const StudyFile& study, const StudyLayout& layout, const std::string& results_csv,
                                   const std::string& dir, std::ostream* notes);

}  // namespace blockwork::studies
