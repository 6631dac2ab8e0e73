// Exact numbers: see numbers.h.
#include <blockwork/io/numbers.h>

#include <blockwork/framework/types.h>

#include <charconv>
#include <limits>

namespace blockwork::io {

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
  if (body == "inf" || body == "Inf" || body == "INF" || body == ".inf" || body == ".Inf" || body == ".INF" ||
      body == "infinity" || body == "Infinity") {
    return sign * std::numeric_limits<double>::infinity();
  }
  if (body == "nan" || body == "NaN" || body == "NAN" || body == ".nan" || body == ".NaN" || body == ".NAN") {
    throw Error(what + ": NaN is not accepted in a diagram file");
  }
  double x = 0.0;
  const char* first = body.data();
  const char* last = body.data() + body.size();
  const std::from_chars_result r = std::from_chars(first, last, x, std::chars_format::general);
  if (body.empty() || r.ec == std::errc::invalid_argument || r.ptr != last || body[0] == '+' || body[0] == '-') {
    throw Error(what + ": expected a number, got '" + text + "'");
  }
  if (r.ec == std::errc::result_out_of_range) {
    throw Error(what + ": '" + text + "' is out of the range of a double (about ±1.8e308)");
  }
  return sign * x;
}

}  // namespace blockwork::io
