// CSV lines as studies write them (RFC 4180): a cell is quoted when it
// holds a comma, a quote or a space at either end, its quotes doubled; a
// line break or tab inside a cell becomes a space, so that one case is
// one line of results.csv and of the journal. Internal to studies/.
#pragma once

#include <string>
#include <vector>

namespace blockwork::studies {

/// One cell, quoted if needed.
std::string CsvCell(const std::string& text);
/// The cells joined by commas (no line break).
std::string CsvLine(const std::vector<std::string>& cells);

}  // namespace blockwork::studies
