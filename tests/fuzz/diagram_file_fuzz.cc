// libFuzzer target: a diagram file, parsed (ParseDiagramFile) and built
// (BuildDiagram, no simulation) with the standard registry.
//
// The contract it checks: whatever the text, the loader either returns a
// built diagram or throws blockwork::Error. Anything else is a finding and
// ends the run: another exception (uncaught here, so std::terminate), a
// crash or sanitizer report, a leak, a hang (-timeout) or memory beyond
// -rss_limit_mb (a size no cap of framework/limits.h or io/yaml_tree.h stops).
//
// Files: relative `include:` and `base:` paths resolve in the current
// folder, which scripts/fuzz.sh makes a fresh temporary folder holding only
// copies of tests/fuzz/files/ (a sub-diagram, a base file, a file that
// includes itself) and of the paper's files (diagrams/paper/). An input whose include or base path is absolute or
// climbs out with ".." is skipped, so the fuzzer never reads a file of the
// machine (a device or a /proc file could block).
//
// Built by the fuzz build (-DBLOCKWORK_FUZZ=ON, clang) with libFuzzer's
// main; the normal builds link it with replay_main.cc instead and run the
// corpus as the test diagram_file_fuzz_corpus.
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/yaml_tree.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace {

using blockwork::io::YamlNode;

// True if some `include:` or `base:` value of the tree names a path outside
// the current folder.
bool NamesOutsideFile(const YamlNode& n) {
  if (n.is_map()) {
    for (int k = 0; k < n.map_size(); ++k) {
      const YamlNode& v = n.value_at(k);
      if ((n.key(k).value == "include" || n.key(k).value == "base") && v.is_scalar()) {
        const std::filesystem::path p(v.value);
        if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return true;
        for (const auto& part : p) {
          if (part == "..") return true;
        }
      }
    }
  }
  for (const YamlNode& item : n.items) {
    if (NamesOutsideFile(item)) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (NamesOutsideFile(blockwork::io::ParseYaml(text, "<fuzz>"))) return -1;  // not kept in the corpus
  } catch (const blockwork::Error&) {
    // Not YAML the loader accepts: it reads no file, and must reject it the same way below.
  }
  try {
    const blockwork::io::DiagramFile file = blockwork::io::ParseDiagramFile(text, "<fuzz>");
    const blockwork::io::BuiltDiagram built = blockwork::io::BuildDiagram(file);
  } catch (const blockwork::Error&) {
    // The one accepted way to refuse a file.
  }
  return 0;
}
