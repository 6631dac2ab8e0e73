// What `blockwork check FILE` prints about a valid file: its blocks with
// their types, its states, its ports and each output's direct feedthrough,
// every name in the path grammar of docs/diagram-files.md ("Paths").
#pragma once

#include <blockwork/io/run.h>

#include <string>

namespace blockwork::tools {

/// The listing of `file`, built as `run` (its loggers left out).
std::string CheckListing(const io::DiagramFile& file, const io::PreparedRun& run);

}  // namespace blockwork::tools
