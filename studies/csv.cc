// CSV lines: see csv.h.
#include <blockwork/studies/csv.h>

namespace blockwork::studies {

std::string CsvCell(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  const bool quote = t.find_first_of(",\"") != std::string::npos || (!t.empty() && (t.front() == ' ' || t.back() == ' '));
  if (!quote) return t;
  std::string out = "\"";
  for (char c : t) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvLine(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    out += CsvCell(cells[i]);
  }
  return out;
}

}  // namespace blockwork::studies
