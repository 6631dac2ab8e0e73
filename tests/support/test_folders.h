// Scratch folders of the tests that write files, under the build tree, and
// reading back what was written.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork::test {

/// BLOCKWORK_BINARY_DIR/<area>/<name>, removed if it exists and made empty.
inline std::filesystem::path FreshFolder(const std::string& area, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(BLOCKWORK_BINARY_DIR) / area / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The entries of `dir`, sorted: their names, or with `recursive` every
/// file and folder below it as a path relative to `dir`.
inline std::vector<std::string> SortedEntries(const std::filesystem::path& dir, bool recursive = false) {
  std::vector<std::string> names;
  if (recursive) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
      names.push_back(std::filesystem::relative(e.path(), dir).string());
  } else {
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The whole content of the file at `path`, as bytes ("" when it cannot be read).
inline std::string ReadFileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace blockwork::test
