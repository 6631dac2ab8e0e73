// Exact numbers: see numbers.h.
#include <blockwork/io/numbers.h>

#include <blockwork/framework/types.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

namespace blockwork::io {

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// For a decimal `body` (no sign) that std::from_chars finds out of range:
// true when it is too large (overflow), false when too small (it would
// round to 0). The decimal exponent of the leading digit decides.
bool TooLarge(const std::string& body) {
  const std::size_t e = body.find_first_of("eE");
  const std::string mantissa = body.substr(0, e);
  long long exponent = 0;
  if (e != std::string::npos) {
    const char* first = body.data() + e + 1;
    const char* last = body.data() + body.size();
    const bool negative = first < last && *first == '-';
    if (first < last && (*first == '+' || *first == '-')) ++first;
    if (std::from_chars(first, last, exponent).ec != std::errc()) {
      exponent = std::numeric_limits<long long>::max() / 2;
    }
    if (negative) exponent = -exponent;
  }
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t lead = mantissa.find_first_of("123456789");
  if (lead == std::string::npos) return false;
  const long long digit_exponent = lead < point ? static_cast<long long>(point - lead - 1)
                                                : -static_cast<long long>(lead - point);
  return digit_exponent + exponent >= 0;
}

}  // namespace

std::string FormatNumber(double x) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, r.ptr);
}

double ParseNumber(const std::string& text, const std::string& what) {
  std::string body = text;
  double sign = 1.0;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    sign = body[0] == '-' ? -1.0 : 1.0;
    body.erase(0, 1);
  }
  const std::string lower = Lower(body);
  if (lower == "inf" || lower == ".inf" || lower == "infinity") return sign * std::numeric_limits<double>::infinity();
  // std::from_chars reads "nan", "NaN(123)", ... in any case: refuse them all here.
  if (lower.compare(0, 3, "nan") == 0 || lower.compare(0, 4, ".nan") == 0) {
    throw Error(what + ": NaN is not accepted in a diagram file");
  }
  double x = 0.0;
  const char* first = body.data();
  const char* last = body.data() + body.size();
  const std::from_chars_result r = std::from_chars(first, last, x, std::chars_format::general);
  if (body.empty() || r.ec == std::errc::invalid_argument || r.ptr != last || body[0] == '+' || body[0] == '-' ||
      (r.ec == std::errc() && !std::isfinite(x))) {
    throw Error(what + ": expected a number, got '" + text + "'");
  }
  if (r.ec == std::errc::result_out_of_range) {
    if (TooLarge(body)) throw Error(what + ": '" + text + "' is out of the range of a double (about ±1.8e308)");
    throw Error(what + ": '" + text + "' is too small for a double: it would be 0 (the smallest is about 4.9e-324)");
  }
  return sign * x;
}

}  // namespace blockwork::io
