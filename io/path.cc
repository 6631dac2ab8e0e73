// The path grammar: see path.h.
#include <blockwork/io/path.h>

#include <blockwork/framework/types.h>

#include <charconv>

namespace blockwork::io {

std::string Path::block_path() const {
  std::string out;
  for (const std::string& b : blocks) out += (out.empty() ? "" : "/") + b;
  return out;
}

std::string Path::ToString() const {
  std::string out = block_path();
  if (!member.empty()) out += "." + member;
  for (long i : indices) out += "[" + std::to_string(i) + "]";
  return out;
}

Path ParsePath(const std::string& text) {
  auto fail = [&](const std::string& what) -> void {
    throw Error("path '" + text + "': " + what +
                " (the grammar: block/inner.member[i][j]; see docs/diagram-files.md, \"Paths\")");
  };
  Path path;
  std::size_t pos = 0;
  const std::size_t n = text.size();
  auto is_reserved = [](char c) { return c == '/' || c == '.' || c == '[' || c == ']'; };
  auto read_name = [&](const char* what) {
    const std::size_t start = pos;
    while (pos < n && !is_reserved(text[pos])) ++pos;
    if (pos == start) fail(std::string("empty ") + what + " name at character " + std::to_string(start + 1));
    return text.substr(start, pos - start);
  };
  if (n == 0) fail("empty");
  if (text[0] != '.' && text[0] != '[') {
    path.blocks.push_back(read_name("block"));
    while (pos < n && text[pos] == '/') {
      ++pos;
      path.blocks.push_back(read_name("block"));
    }
  }
  if (pos < n && text[pos] == '.') {
    ++pos;
    path.member = read_name("port or parameter");
  }
  while (pos < n && text[pos] == '[') {
    ++pos;
    const std::size_t start = pos;
    while (pos < n && text[pos] >= '0' && text[pos] <= '9') ++pos;
    long index = 0;
    const auto r = std::from_chars(text.data() + start, text.data() + pos, index);
    if (pos == start || r.ec != std::errc() || r.ptr != text.data() + pos) {
      fail("an index must be a non-negative integer, at character " + std::to_string(start + 1));
    }
    if (pos >= n || text[pos] != ']') fail("missing ']' at character " + std::to_string(pos + 1));
    ++pos;
    path.indices.push_back(index);
  }
  if (pos < n) fail("unexpected '" + std::string(1, text[pos]) + "' at character " + std::to_string(pos + 1));
  if (path.blocks.empty() && path.member.empty()) fail("names no block");
  return path;
}

}  // namespace blockwork::io
