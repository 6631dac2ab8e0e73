// Figures of a study's results: see study_plot.h.
#include <blockwork/studies/study_plot.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/helper_program.h>
#include <blockwork/io/numbers.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace blockwork::studies {

namespace {

namespace fs = std::filesystem;

constexpr const char* kProgram = "blockwork sweep";

// results.csv as rows of cells (RFC 4180, as csv.h writes them: a quoted
// cell may hold commas and doubled quotes; no cell holds a line break).
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') cell += c;
      else if (i + 1 < text.size() && text[i + 1] == '"') cell += text[++i];
      else quoted = false;
      continue;
    }
    any = true;
    if (c == '"' && cell.empty()) quoted = true;
    else if (c == ',') {
      row.push_back(std::move(cell));
      cell.clear();
    } else if (c == '\n') {
      if (!cell.empty() && cell.back() == '\r') cell.pop_back();
      row.push_back(std::move(cell));
      cell.clear();
      rows.push_back(std::move(row));
      row.clear();
      any = false;
    } else cell += c;
  }
  if (quoted) throw Error("--plot: results.csv ends inside a quoted cell");
  if (any) {
    row.push_back(std::move(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

// A cell's number when it is a finite one ("" and "nan" are not).
std::optional<double> Finite(const std::string& cell) {
  if (cell.empty()) return std::nullopt;
  try {
    const double x = io::ParseNumber(cell, "a results.csv cell");
    if (std::isfinite(x)) return x;
  } catch (const Error&) {
  }
  return std::nullopt;
}

// A value for a legend or a panel title: a number in 4 significant digits
// ("176.8" for 176.77669529663694), other text as it is.
std::string Label(const std::string& value) {
  const std::optional<double> x = Finite(value);
  if (!x) return value;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", *x);
  return buffer;
}

// figures/<stem>: the metric's name with ']' dropped and every other
// character but letters, digits, '_', '-' and '.' (not first) made '_'
// ("lag_end[0]" -> "lag_end_0"), kept apart from the stems already taken.
std::string Stem(const std::string& name, std::set<std::string>& taken) {
  std::string s;
  for (char c : name) {
    if (c == ']') continue;
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || (c == '.' && !s.empty());
    s += plain ? c : '_';
  }
  if (s.empty()) s = "metric";
  std::string stem = s;
  for (int k = 2; taken.count(stem); ++k) stem = s + "_" + std::to_string(k);
  taken.insert(stem);
  return stem;
}

// One grid axis as the figures see it.
struct GridAxis {
  const ParameterAxis* axis{nullptr};
  int column{0};       // its results.csv column
  std::string name;    // its legend name: the parameter's name, or its path when two grid axes share one
  bool numeric{true};  // every value a finite number (else the x axis is the values' order)
};

// One case as the figures see it.
struct Case {
  long id{0};
  std::vector<std::size_t> grid;        // the index of its value on each grid axis
  std::vector<std::string> metrics;     // its metric cells
  bool ok{false};                       // completed or stopped
};

// The curves of a figure: which block of the data file each one is, in
// which panel, with which legend.
struct Curve {
  int index{0};  // the data file's block (gnuplot's `index`)
  int line{1};   // its line type: 1 + the combination's position among all of them
  std::string title;
};

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k) out += (k ? sep : "") + parts[k];
  return out;
}

// The title's second line: what was left out, or "" when nothing was.
std::string LeftOut(const std::map<std::string, long>& failed, long cases, long not_finite) {
  std::vector<std::string> parts;
  long n = 0;
  for (const auto& [status, count] : failed) {
    parts.push_back(std::to_string(count) + " " + status);
    n += count;
  }
  std::string out;
  if (n > 0) out = std::to_string(n) + " of " + std::to_string(cases) + " cases left out (" + Join(parts, ", ") + ")";
  if (not_finite > 0)
    out += std::string(out.empty() ? "" : "; ") + std::to_string(not_finite) + " value" + (not_finite == 1 ? "" : "s") +
           " not finite";
  return out;
}

// A gnuplot string expression of one or two lines.
std::string Title(const std::string& first, const std::string& second) {
  return second.empty() ? GnuplotString(first) : GnuplotString(first) + " . \"\\n\" . " + GnuplotString(second);
}

std::string Terminal(const std::string& svg, int width, int height) {
  return "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
         " dynamic noenhanced font 'DejaVu Sans,11'; set output " + GnuplotString(svg) + "; ";
}

// The data (figures/<stem>.dat) and gnuplot commands of one metric.
struct Figure {
  std::string data;
  std::string commands;  // "" when there is nothing to draw
};

class Plotter {
 public:
  Plotter(const StudyFile& study, const StudyLayout& layout, const std::string& results_csv)
      : study_(study), layout_(layout) {
    const std::vector<std::vector<std::string>> rows = ParseCsv(results_csv);
    if (rows.empty()) throw Error("--plot: results.csv is empty");
    const std::vector<std::string>& header = rows[0];
    if (header != ParseCsv(layout.results_header() + "\n").at(0))
      throw Error("--plot: results.csv's header is not the study's (" + layout.results_header() + ")");
    const std::size_t metric0 = 1 + layout.parameter_columns.size();
    const std::size_t status = metric0 + layout.metric_columns.size();
    int column = 1;
    for (const ParameterAxis& a : study.parameters) {
      if (a.is_grid()) {
        GridAxis g;
        g.axis = &a;
        g.column = column;
        for (const std::string& v : a.values) g.numeric = g.numeric && Finite(v).has_value();
        grid_.push_back(g);
      }
      column += static_cast<int>(a.columns().size());
    }
    std::set<std::string> names;
    bool clash = false;
    for (GridAxis& g : grid_) {
      const std::string& p = g.axis->path;
      const std::size_t dot = p.rfind('.');
      g.name = dot == std::string::npos ? p : p.substr(dot + 1);
      clash = clash || !names.insert(g.name).second;
    }
    if (clash)
      for (GridAxis& g : grid_) g.name = g.axis->path;

    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string>& row = rows[r];
      const std::string where = "--plot: results.csv line " + std::to_string(r + 1) + ": ";
      if (row.size() != header.size())
        throw Error(where + std::to_string(row.size()) + " cells, expected " + std::to_string(header.size()));
      Case c;
      c.id = static_cast<long>(r - 1);
      if (row[0] != std::to_string(c.id)) throw Error(where + "case " + row[0] + ", expected " + std::to_string(c.id));
      // Case id = grid index * samples + sample, the first axis outermost (cases.h).
      long g = c.id / study.samples;
      c.grid.assign(grid_.size(), 0);
      for (std::size_t k = grid_.size(); k-- > 0;) {
        const long n = static_cast<long>(grid_[k].axis->values.size());
        c.grid[k] = static_cast<std::size_t>(g % n);
        g /= n;
        if (row[static_cast<std::size_t>(grid_[k].column)] != grid_[k].axis->values[c.grid[k]])
          throw Error(where + grid_[k].axis->path + " is '" + row[static_cast<std::size_t>(grid_[k].column)] +
                      "', expected '" + grid_[k].axis->values[c.grid[k]] + "' for case " + row[0]);
      }
      c.metrics.assign(row.begin() + static_cast<long>(metric0), row.begin() + static_cast<long>(status));
      c.ok = row[status] == to_string(CaseStatus::kCompleted) || row[status] == to_string(CaseStatus::kStopped);
      if (!c.ok) ++failed_[row[status]];
      cases_.push_back(std::move(c));
    }
    if (static_cast<long>(cases_.size()) != CaseCount(study))
      throw Error("--plot: results.csv has " + std::to_string(cases_.size()) + " cases, the study " +
                  std::to_string(CaseCount(study)));
  }

  Figure Make(std::size_t metric, const std::string& data_path, const std::string& svg) const {
    return grid_.empty() ? Histogram(metric, data_path, svg) : Curves(metric, data_path, svg);
  }

 private:
  // The most curves one plot shows; with more, and a third grid axis, one
  // panel per value of the last grid axis.
  static constexpr std::size_t kMaxCurves = 12;

  std::string Header(std::size_t metric, const std::string& what) const {
    return "# " + layout_.metric_columns[metric] + " of study " + study_.name + " (blockwork sweep --plot): " + what +
           "\n# the numbers as results.csv has them; failed cases and values that are not finite left out\n";
  }

  // Against the first grid axis, one curve per combination of the other
  // axes' values (the panels' axis aside).
  Figure Curves(std::size_t m, const std::string& data_path, const std::string& svg) const {
    std::size_t combinations = 1;
    for (std::size_t k = 1; k < grid_.size(); ++k) combinations *= grid_[k].axis->values.size();
    const bool panels = combinations > kMaxCurves && grid_.size() >= 3;
    const std::size_t curve_end = panels ? grid_.size() - 1 : grid_.size();  // curves over grid_[1, curve_end)
    const std::size_t panel_count = panels ? grid_.back().axis->values.size() : 1;
    const GridAxis& x = grid_[0];

    // Cases by (panel, curve), in id order (so by x, then sample).
    std::map<std::pair<std::size_t, std::size_t>, std::vector<const Case*>> groups;
    auto curve_of = [&](const Case& c) {
      std::size_t k = 0;
      for (std::size_t a = 1; a < curve_end; ++a) k = k * grid_[a].axis->values.size() + c.grid[a];
      return k;
    };
    long not_finite = 0;
    double y_lo = INFINITY, y_hi = -INFINITY;
    for (const Case& c : cases_) {
      if (!c.ok) continue;
      const std::optional<double> y = Finite(c.metrics[m]);
      if (!y) {
        ++not_finite;
        continue;
      }
      y_lo = std::min(y_lo, *y);
      y_hi = std::max(y_hi, *y);
      groups[{panels ? c.grid.back() : 0, curve_of(c)}].push_back(&c);
    }

    Figure f;
    f.data = Header(m, "one block per curve (gnuplot's index), columns case, " + x.axis->path +
                           (x.numeric ? "" : " (the value's position in the list)") + ", " +
                           layout_.metric_columns[m]);
    std::vector<std::vector<Curve>> curves(panel_count);
    int index = 0;
    for (const auto& [key, members] : groups) {
      const Case& first = *members.front();
      std::vector<std::string> legend;
      for (std::size_t a = 1; a < curve_end; ++a)
        legend.push_back(grid_[a].name + " = " + Label(grid_[a].axis->values[first.grid[a]]));
      std::string block = "# " + (legend.empty() ? std::string("all cases") : Join(legend, ", "));
      if (panels) block += " (panel " + grid_.back().name + " = " + Label(grid_.back().axis->values[key.first]) + ")";
      f.data += (index ? "\n\n" : "") + block + "\n";
      for (const Case* c : members)
        f.data += std::to_string(c->id) + " " + (x.numeric ? x.axis->values[c->grid[0]] : std::to_string(c->grid[0])) +
                  " " + c->metrics[m] + "\n";
      curves[key.first].push_back({index++, static_cast<int>(key.second) + 1, Join(legend, ", ")});
    }
    if (index == 0) return f;

    const std::string name = layout_.metric_columns[m] + " (study " + study_.name + ")";
    const std::string second = LeftOut(failed_, static_cast<long>(cases_.size()), not_finite);
    const std::size_t cols = std::min<std::size_t>(panel_count, 3), rows = (panel_count + cols - 1) / cols;
    std::ostringstream g;
    g << Terminal(svg, panels ? 520 * static_cast<int>(cols) : 900, panels ? 440 * static_cast<int>(rows) + 60 : 560);
    g << "set grid; set key noenhanced opaque; set xlabel " << GnuplotString(x.axis->path) << " noenhanced; set ylabel "
      << GnuplotString(layout_.metric_columns[m]) << " noenhanced; ";
    std::string ranges;
    if (!x.numeric) {
      std::vector<std::string> tics;
      for (std::size_t k = 0; k < x.axis->values.size(); ++k)
        tics.push_back(GnuplotString(x.axis->values[k]) + " " + std::to_string(k));
      ranges = "set xtics (" + Join(tics, ", ") + "); set xrange [-0.5:" + std::to_string(x.axis->values.size()) +
               "-0.5]; ";
    } else {
      // Tics at the grid's values (up to 12 of them), 5 % of the span beside them.
      std::vector<double> v;
      for (const std::string& s : x.axis->values) v.push_back(*Finite(s));
      const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
      const bool log = x.axis->log_spacing && lo > 0;
      if (log) ranges = "set logscale x; ";
      if (hi > lo) {
        const double a = log ? lo / std::pow(hi / lo, 0.05) : lo - 0.05 * (hi - lo);
        const double b = log ? hi * std::pow(hi / lo, 0.05) : hi + 0.05 * (hi - lo);
        ranges += "set xrange [" + io::FormatNumber(a) + ":" + io::FormatNumber(b) + "]; ";
      }
      if (v.size() <= kMaxCurves) {
        std::vector<std::string> tics;
        for (std::size_t k = 0; k < v.size(); ++k)
          tics.push_back(GnuplotString(Label(x.axis->values[k])) + " " + x.axis->values[k]);
        ranges += "set xtics (" + Join(tics, ", ") + "); ";
      }
    }
    // Panels share the y range (5 % beside the values), so that they compare.
    if (panels && y_hi > y_lo && std::isfinite(y_hi - y_lo))
      ranges += "set yrange [" + io::FormatNumber(y_lo - 0.05 * (y_hi - y_lo)) + ":" +
                io::FormatNumber(y_hi + 0.05 * (y_hi - y_lo)) + "]; ";
    g << ranges;
    const std::string style = study_.samples > 1 ? "points" : "linespoints";
    if (panels)
      g << "set multiplot layout " << rows << "," << cols << " title " << Title(name, second) << " noenhanced; ";
    else g << "set title " << Title(name, second) << " noenhanced; ";
    for (std::size_t p = 0; p < panel_count; ++p) {
      if (panels)
        g << "set title " << GnuplotString(grid_.back().name + " = " + Label(grid_.back().axis->values[p]))
          << " noenhanced; ";
      if (curves[p].empty()) {
        g << "unset logscale x; set xrange [0:1]; set yrange [0:1]; "
          << "set label 1 'no case to draw' at graph 0.5,0.5 center; "
          << "plot NaN notitle; unset label 1; set autoscale; " << ranges;
        continue;
      }
      std::vector<std::string> plots;
      for (std::size_t k = 0; k < curves[p].size(); ++k) {
        // The same combination has the same line type in every panel.
        plots.push_back(GnuplotString(data_path) + " index " + std::to_string(curves[p][k].index) +
                        " using 2:3 with " + style + " lt " + std::to_string(curves[p][k].line) + " title " +
                        (curves[p][k].title.empty() ? "''" : GnuplotString(curves[p][k].title)));
      }
      g << "plot " << Join(plots, ", ") << "; ";
    }
    if (panels) g << "unset multiplot; ";
    g << "unset output; ";
    f.commands = g.str();
    return f;
  }

  // A study without a grid: a histogram of the metric over the cases.
  Figure Histogram(std::size_t m, const std::string& data_path, const std::string& svg) const {
    std::vector<std::pair<long, double>> values;
    Figure f;
    f.data = Header(m, "index 0: the values (case, " + layout_.metric_columns[m] +
                           "); index 1: the histogram's bins (low, high, cases)");
    long not_finite = 0;
    for (const Case& c : cases_) {
      if (!c.ok) continue;
      const std::optional<double> x = Finite(c.metrics[m]);
      if (!x) {
        ++not_finite;
        continue;
      }
      values.emplace_back(c.id, *x);
      f.data += std::to_string(c.id) + " " + c.metrics[m] + "\n";
    }
    if (values.empty()) return f;
    double lo = values[0].second, hi = lo;
    for (const auto& v : values) lo = std::min(lo, v.second), hi = std::max(hi, v.second);
    // About sqrt(n) bins (at most 50) over [min, max]; one bin around a single value.
    std::size_t bins = std::min<std::size_t>(50, static_cast<std::size_t>(std::ceil(std::sqrt(values.size()))));
    double width = (hi - lo) / static_cast<double>(bins);
    if (!(hi > lo) || !(width > 0) || !std::isfinite(width)) {
      bins = 1;
      width = lo != 0 ? std::abs(lo) * 0.1 : 1.0;
      lo -= 0.5 * width;
      hi = lo + width;
    }
    std::vector<long> count(bins, 0);
    for (const auto& v : values)
      ++count[std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, std::floor((v.second - lo) / width))))];
    f.data += "\n\n# bins: low high cases\n";
    for (std::size_t b = 0; b < bins; ++b)
      f.data += io::FormatNumber(lo + static_cast<double>(b) * width) + " " +
                io::FormatNumber(b + 1 == bins ? hi : lo + static_cast<double>(b + 1) * width) + " " +
                std::to_string(count[b]) + "\n";

    const std::string second = LeftOut(failed_, static_cast<long>(cases_.size()), not_finite);
    std::ostringstream g;
    g << Terminal(svg, 900, 560) << "set grid; set title "
      << Title(layout_.metric_columns[m] + " over " + std::to_string(values.size()) + " cases (study " + study_.name +
                   ")",
               second)
      << " noenhanced; set xlabel " << GnuplotString(layout_.metric_columns[m]) << " noenhanced; set ylabel 'cases'; "
      << "set yrange [0:*]; set style fill solid 0.5 border -1; plot " << GnuplotString(data_path)
      << " index 1 using (($1+$2)/2):3:($2-$1) with boxes notitle; unset output; ";
    f.commands = g.str();
    return f;
  }

  const StudyFile& study_;
  const StudyLayout& layout_;
  std::vector<GridAxis> grid_;
  std::vector<Case> cases_;
  std::map<std::string, long> failed_;  // cases not completed or stopped, by status
};

}  // namespace

std::vector<std::string> PlotStudy(const StudyFile& study, const StudyLayout& layout, const std::string& results_csv,
                                   const std::string& dir, std::ostream* notes) {
  const std::string gnuplot = FindProgram("gnuplot");
  if (gnuplot.empty()) {
    if (notes) *notes << "note: gnuplot not found; no figures (install gnuplot-nox)\n";
    return {};
  }
  const Plotter plotter(study, layout, results_csv);
  const fs::path figures = fs::path(dir) / "figures";
  CreateFolders(figures.string());
  std::vector<std::string> written;
  std::set<std::string> stems;
  for (std::size_t m = 0; m < layout.metric_columns.size(); ++m) {
    const std::string stem = Stem(layout.metric_columns[m], stems);
    const std::string data_path = fs::absolute(figures / (stem + ".dat")).string();
    const Figure f = plotter.Make(m, data_path, stem + ".svg");
    WriteFileAtomically(data_path, f.data, kProgram);
    written.push_back("figures/" + stem + ".dat");
    if (f.commands.empty()) {
      if (notes)
        *notes << "note: metric '" << layout.metric_columns[m]
               << "' has no finite value of a completed case; no figure\n";
      continue;
    }
    const GnuplotFigures drawn = MakeFiguresWithGnuplot(gnuplot, {"-e", f.commands}, figures.string());
    if (drawn.exit_status != 0)
      throw Error("--plot: gnuplot exited with status " + std::to_string(drawn.exit_status) + " drawing figures/" +
                  stem + ".svg");
    if (!drawn.problems.empty()) throw Error("--plot: " + drawn.problems.front());
    for (const std::string& name : drawn.names) written.push_back("figures/" + name);
  }
  return written;
}

}  // namespace blockwork::studies
