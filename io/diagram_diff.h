// Variant files from two diagram files: the edits (remove, disconnect,
// unexport, add, connect, export, repoint, set, and the settings that
// differ) that turn a base into a variant, written as a file with `base:`
// (docs/diagram-files.md, "Variants"). Loading that file gives the
// variant's description exactly: same blocks in the same order, same
// connections and exports in the same order, same parameters.
#pragma once

#include <blockwork/io/diagram_file.h>

#include <string>

namespace blockwork::io {

/// The variant file (YAML text) that starts from `base_path` (as the file
/// will name it, relative to its own folder) and edits `base` into
/// `variant`; `comment` (may be empty) becomes its first comment lines.
/// Throws blockwork::Error when the variant cannot be expressed by the
/// edits of a variant file: a block or connection kept from the base but
/// moved (edits only remove and append), a parameter or metric the variant
/// drops, a nested diagram turned into a block or the reverse under one name
/// is fine (removed and added), a different root name is written as `name:`.
std::string FormatVariantFile(const DiagramFile& base, const DiagramFile& variant, const std::string& base_path,
                              const std::string& comment = "",
                              const BlockRegistry& registry = StandardBlockRegistry());

}  // namespace blockwork::io
