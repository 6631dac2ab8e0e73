#include "blocks/block_checks.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace blockwork {
namespace block_checks {

std::string FormatDouble(double x) {
  std::ostringstream s;
  s.precision(std::numeric_limits<double>::max_digits10);
  s << x;
  // Prefer the short form when it round-trips ("0.1" rather than "0.10000000000000001").
  for (int p = 1; p < std::numeric_limits<double>::max_digits10; ++p) {
    std::ostringstream t;
    t.precision(p);
    t << x;
    // strtod, not stod: stod throws on subnormals (ERANGE).
    if (!std::isfinite(x) || std::strtod(t.str().c_str(), nullptr) == x) return t.str();
  }
  return s.str();
}

std::string FormatVector(const Vector& v) {
  std::string out = "[";
  const int shown = v.size() > 8 ? 8 : static_cast<int>(v.size());
  for (int i = 0; i < shown; ++i) {
    if (i > 0) out += ", ";
    out += FormatDouble(v[i]);
  }
  if (shown < v.size()) out += ", ... (" + std::to_string(v.size()) + " entries)";
  return out + "]";
}

std::string FormatInts(const std::vector<int>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(v[i]);
  }
  return out + "]";
}

void Throw(const std::string& kind, const std::string& name, const std::string& param,
           const std::string& value_text, const std::string& expectation) {
  throw Error(kind + " '" + name + "': parameter '" + param + "' is " + value_text + "; expected " +
              expectation);
}

void CheckSize(const std::string& kind, const std::string& name, const std::string& param, int size) {
  if (size <= 0) Throw(kind, name, param, std::to_string(size), "a size > 0");
}

void CheckSizes(const std::string& kind, const std::string& name, const std::string& param,
                const std::vector<int>& sizes) {
  if (sizes.empty()) Throw(kind, name, param, "empty", "at least one size");
  for (int s : sizes) {
    if (s <= 0) Throw(kind, name, param, FormatInts(sizes), "every size > 0");
  }
}

void CheckPositive(const std::string& kind, const std::string& name, const std::string& param,
                   double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    Throw(kind, name, param, FormatDouble(value), "a finite value > 0");
  }
}

void CheckNonNegative(const std::string& kind, const std::string& name, const std::string& param,
                      double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    Throw(kind, name, param, FormatDouble(value), "a finite value >= 0");
  }
}

void CheckPositive(const std::string& kind, const std::string& name, const std::string& param,
                   const Vector& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!(value[i] > 0.0) || !std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite and > 0 (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckNonNegative(const std::string& kind, const std::string& name, const std::string& param,
                      const Vector& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!(value[i] >= 0.0) || !std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite and >= 0 (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckFinite(const std::string& kind, const std::string& name, const std::string& param,
                 const Vector& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckVectorSize(const std::string& kind, const std::string& name, const std::string& param,
                     const Vector& value, int expected) {
  if (value.size() != expected) {
    Throw(kind, name, param, "of size " + std::to_string(value.size()),
          "size " + std::to_string(expected));
  }
}

const Context& OwnContext(const System& self, const Context& context) {
  if (&context.system() == &self) return context;
  return context.GetSubsystemContext(self);
}

Context& OwnContext(const System& self, Context& context) {
  if (&context.system() == &self) return context;
  return context.GetMutableSubsystemContext(self);
}

}  // namespace block_checks
}  // namespace blockwork
