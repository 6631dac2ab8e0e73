// WriteFileAtomically: a file that is written whole or not at all.
//
// The text goes to a temporary file in the target's folder, created with a
// name no other writer uses (process id, a random number, O_EXCL), and is
// then renamed over the target. Readers never see a partial file, and the
// processes of a parameter sweep writing into one folder never share a
// temporary. On failure the temporary is removed and a blockwork::Error
// says "<who>: cannot write '<path>': <what failed> (<system reason>)".
#pragma once

#include <string>

namespace blockwork {

/// Writes `text` to `path` whole or not at all (see the file comment); errors
/// start with `who`.
void WriteFileAtomically(const std::string& path, const std::string& text,
                         const std::string& who = "WriteFileAtomically");

}  // namespace blockwork
