#include <blockwork/blocks/block_checks.h>

#include <blockwork/framework/limits.h>

#include <charconv>
#include <cmath>

namespace blockwork {
namespace block_checks {

std::string FormatDouble(double x) {
  // The shortest text that reads back as x, fixed or scientific, whichever
  // is shorter: "0.1", "100", "2.5e-07", "inf" (not %g's "1e+02" for 100).
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, r.ptr);
}

std::string FormatVector(const Eigen::Ref<const Vector>& v) {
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
  if (size > limits::kMaxVectorSize)
    Throw(kind, name, param, std::to_string(size),
          "a size <= " + std::to_string(limits::kMaxVectorSize) + " (limits::kMaxVectorSize)");
}

void CheckSizes(const std::string& kind, const std::string& name, const std::string& param,
                const std::vector<int>& sizes) {
  if (sizes.empty()) Throw(kind, name, param, "empty", "at least one size");
  for (int s : sizes) {
    if (s <= 0) Throw(kind, name, param, FormatInts(sizes), "every size > 0");
    if (s > limits::kMaxVectorSize)
      Throw(kind, name, param, FormatInts(sizes),
            "every size <= " + std::to_string(limits::kMaxVectorSize) + " (limits::kMaxVectorSize)");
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
  CheckAtLeast(kind, name, param, value, 0.0);
}

void CheckPositive(const std::string& kind, const std::string& name, const std::string& param,
                   const Eigen::Ref<const Vector>& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!(value[i] > 0.0) || !std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite and > 0 (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckNonNegative(const std::string& kind, const std::string& name, const std::string& param,
                      const Eigen::Ref<const Vector>& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!(value[i] >= 0.0) || !std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite and >= 0 (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckFinite(const std::string& kind, const std::string& name, const std::string& param,
                 const Eigen::Ref<const Vector>& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!std::isfinite(value[i])) {
      Throw(kind, name, param, FormatVector(value),
            "every entry finite (entry " + std::to_string(i) + " is not)");
    }
  }
}

void CheckFinite(const std::string& kind, const std::string& name, const std::string& param,
                 double value) {
  if (!std::isfinite(value)) Throw(kind, name, param, FormatDouble(value), "a finite value");
}

void CheckAtLeast(const std::string& kind, const std::string& name, const std::string& param,
                  double value, double minimum) {
  if (!(value >= minimum) || !std::isfinite(value)) {
    Throw(kind, name, param, FormatDouble(value), "a finite value >= " + FormatDouble(minimum));
  }
}

void CheckNonNegativeOrInf(const std::string& kind, const std::string& name, const std::string& param,
                           double value) {
  if (!(value >= 0.0)) Throw(kind, name, param, FormatDouble(value), "a value >= 0 (inf allowed)");
}

void CheckZeroOrOne(const std::string& kind, const std::string& name, const std::string& param,
                    const Eigen::Ref<const Vector>& value) {
  for (int i = 0; i < value.size(); ++i) {
    if (!(value[i] == 0.0 || value[i] == 1.0)) {
      Throw(kind, name, param, FormatVector(value),
            "every entry 0 or 1 (entry " + std::to_string(i) + " is not)");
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

void CheckVectorSizeOrEmpty(const std::string& kind, const std::string& name, const std::string& param,
                            const Vector& value, int expected) {
  if (value.size() != 0 && value.size() != expected) {
    Throw(kind, name, param, "of size " + std::to_string(value.size()),
          "size " + std::to_string(expected) + " or empty");
  }
}

Vector Repeated(const std::string& kind, const std::string& name, double value, int size) {
  CheckSize(kind, name, "size", size);
  return Vector::Constant(size, value);
}

void CheckLimits(const std::string& kind, const std::string& name, const Vector& lower, const Vector& upper) {
  if (lower.size() == 0) Throw(kind, name, "lower", "empty", "at least one entry");
  CheckVectorSize(kind, name, "upper", upper, static_cast<int>(lower.size()));
  for (int i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i])) Throw(kind, name, "lower", FormatVector(lower), "no NaN entries");
    if (std::isnan(upper[i])) Throw(kind, name, "upper", FormatVector(upper), "no NaN entries");
    if (lower[i] > upper[i]) {
      Throw(kind, name, "lower", FormatVector(lower),
            "lower <= upper entrywise, but lower[" + std::to_string(i) + "] = " + FormatDouble(lower[i]) +
                " > upper[" + std::to_string(i) + "] = " + FormatDouble(upper[i]));
    }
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
