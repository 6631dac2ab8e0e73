#include <blockwork/framework/limits.h>

#include <blockwork/framework/types.h>

#include <cstdio>

namespace blockwork {

namespace {

// The name as it can be shown in a message: bytes outside printable ASCII
// as \xHH (a name with a newline or invalid UTF-8 must not break the message).
std::string Shown(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

// Decodes one UTF-8 sequence at name[i]; returns its length, 0 if invalid.
int Decode(const std::string& name, std::size_t i, char32_t* cp) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(name[k]); };
  const unsigned char c = byte(i);
  int n = 0;
  char32_t v = 0;
  if (c < 0x80) return *cp = c, 1;
  if ((c & 0xE0) == 0xC0) n = 2, v = c & 0x1F;
  else if ((c & 0xF0) == 0xE0) n = 3, v = c & 0x0F;
  else if ((c & 0xF8) == 0xF0) n = 4, v = c & 0x07;
  else return 0;
  if (i + n > name.size()) return 0;
  for (int k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    v = (v << 6) | (byte(i + k) & 0x3F);
  }
  static const char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (v < kMin[n] || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;  // overlong, beyond, surrogate
  *cp = v;
  return n;
}

bool IsUnicodeSpace(char32_t v) {
  return v == 0x85 || v == 0xA0 || v == 0x1680 || (v >= 0x2000 && v <= 0x200A) || v == 0x2028 || v == 0x2029 ||
         v == 0x202F || v == 0x205F || v == 0x3000 || v == 0xFEFF;
}

}  // namespace

void CheckName(const std::string& name, const std::string& what) {
  const std::string rule =
      " (a name is 1 to " + std::to_string(limits::kMaxNameLength) +
      " bytes of UTF-8 without control characters, whitespace or quotes, and without the characters paths reserve: "
      "/ . [ ] , and ->)";
  auto bad = [&](const std::string& why) {
    throw Error(what + " name '" + Shown(name) + "' is invalid: " + why + rule);
  };
  if (name.empty()) throw Error(what + " name is empty" + rule);
  if (name.size() > static_cast<std::size_t>(limits::kMaxNameLength))
    throw Error(what + " name '" + Shown(name.substr(0, 40)) + "...' is invalid: it is " + std::to_string(name.size()) +
                " bytes long" + rule);
  for (std::size_t i = 0; i < name.size();) {
    char32_t v = 0;
    const int n = Decode(name, i, &v);
    if (n == 0) bad("it is not valid UTF-8 (at byte " + std::to_string(i) + ")");
    if (v < 0x20 || v == 0x7F || (v >= 0x80 && v < 0xA0)) bad("it contains a control character");
    if (v == ' ' || IsUnicodeSpace(v)) bad("it contains whitespace");
    if (v == '\'' || v == '"' || v == '`') bad("it contains a quote");
    if (v == '/' || v == '.' || v == '[' || v == ']' || v == ',')
      bad(std::string("it contains '") + static_cast<char>(v) + "'");
    if (v == '-' && i + 1 < name.size() && name[i + 1] == '>') bad("it contains '->'");
    i += static_cast<std::size_t>(n);
  }
}

void CheckVectorSize(long long size, const std::string& what) {
  if (size <= 0) throw Error(what + " must have a positive size, got " + std::to_string(size));
  if (size > limits::kMaxVectorSize)
    throw Error(what + " has size " + std::to_string(size) + ", more than the limit of " +
                std::to_string(limits::kMaxVectorSize) + " entries (limits::kMaxVectorSize)");
}

}  // namespace blockwork
