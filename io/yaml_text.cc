// YAML text for diagram files: see yaml_text.h.
#include <blockwork/io/yaml_text.h>

#include <blockwork/io/numbers.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

namespace blockwork::io::yaml_text {

using Kind = BlockParameterSpec::Kind;

std::string Scalar(const std::string& s) {
  // Plain: a letter or '_' first, then letters, digits and _ / . ] only ('['
  // starts a YAML list), and not a word YAML reads as a boolean, null or number.
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s.front())) || s.front() == '_');
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '.' || c == ']';
    if (!ok) plain = false;
  }
  if (plain) {
    std::string lower = s;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* reserved : {"true", "false", "null", "yes", "no", "on", "off", "inf", "nan", "y", "n"}) {
      if (lower == reserved) plain = false;
    }
  }
  if (plain) return s;
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\x%02x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string Number(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return FormatNumber(x);
}

std::string Numbers(const std::vector<double>& v) {
  if (v.size() == 1) return Number(v[0]);
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Number(v[i]);
  return out + "]";
}

std::string MatrixText(const std::vector<double>& v) {
  const std::vector<double> data(v.begin() + 2, v.end());
  std::string list = "[";
  for (std::size_t i = 0; i < data.size(); ++i) list += (i ? ", " : "") + Number(data[i]);
  return "{rows: " + Number(v[0]) + ", cols: " + Number(v[1]) + ", data: " + list + "]}";
}

std::string ParameterText(const BlockDescription& block, const BlockParameterSpec& spec) {
  if (spec.kind == Kind::kString) return Scalar(block.strings.at(spec.key));
  const std::vector<double>& v = block.numbers.at(spec.key);
  return spec.kind == Kind::kMatrix ? MatrixText(v) : Numbers(v);
}

std::string Parameters(const BlockDescription& block, const std::string& indent, const BlockRegistry& registry) {
  if (block.numbers.empty() && block.strings.empty()) return "";
  const BlockType& type = registry.Get(block.type);
  std::string out = indent + "parameters:\n";
  std::set<std::string> written;
  for (const BlockParameterSpec& s : type.parameters) {
    const bool given = s.kind == Kind::kString ? block.strings.count(s.key) != 0 : block.numbers.count(s.key) != 0;
    if (!given) continue;
    out += indent + "  " + s.key + ": " + ParameterText(block, s) + "\n";
    written.insert(s.key);
  }
  for (const auto& entry : block.numbers) {
    if (!written.count(entry.first)) {
      throw Error("FormatDiagramFile: block '" + block.name + "' (" + block.type + ") holds parameter '" + entry.first +
                  "', which its type does not declare");
    }
  }
  for (const auto& entry : block.strings) {
    if (!written.count(entry.first)) {
      throw Error("FormatDiagramFile: block '" + block.name + "' (" + block.type + ") holds parameter '" + entry.first +
                  "', which its type does not declare");
    }
  }
  return out;
}

}  // namespace blockwork::io::yaml_text
