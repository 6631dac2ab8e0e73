#include <blockwork/blocks/control/pid_parameters.h>

#include <blockwork/blocks/block_checks.h>

#include <limits>

namespace blockwork::internal {

namespace {
Vector OrConstant(const Vector& v, int n, double value) {
  return v.size() == 0 ? Vector(Vector::Constant(n, value)) : v;
}
}  // namespace

void CheckPidGains(const std::string& kind, const std::string& name, const Vector& kp, const Vector& ki,
                   const Vector& kd) {
  const int n = static_cast<int>(kp.size());
  if (n == 0) block_checks::Throw(kind, name, "kp", "empty", "at least one entry");
  block_checks::CheckSize(kind, name, "kp", n);
  block_checks::CheckFinite(kind, name, "kp", kp);
  block_checks::CheckVectorSize(kind, name, "ki", ki, n);
  block_checks::CheckFinite(kind, name, "ki", ki);
  block_checks::CheckVectorSize(kind, name, "kd", kd, n);
  block_checks::CheckFinite(kind, name, "kd", kd);
}

PidLimits CheckPidLimits(const std::string& kind, const std::string& name, int n, const Vector& kb,
                         const Vector& lower, const Vector& upper, const Vector& initial_integral) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PidLimits out;
  block_checks::CheckVectorSizeOrEmpty(kind, name, "kb", kb, n);
  out.kb = OrConstant(kb, n, 0.0);
  block_checks::CheckNonNegative(kind, name, "kb", out.kb);
  block_checks::CheckVectorSizeOrEmpty(kind, name, "lower", lower, n);
  block_checks::CheckVectorSizeOrEmpty(kind, name, "upper", upper, n);
  out.lower = OrConstant(lower, n, -kInf);
  out.upper = OrConstant(upper, n, kInf);
  block_checks::CheckLimits(kind, name, out.lower, out.upper);
  block_checks::CheckVectorSizeOrEmpty(kind, name, "initial_integral", initial_integral, n);
  out.initial_integral = OrConstant(initial_integral, n, 0.0);
  block_checks::CheckFinite(kind, name, "initial_integral", out.initial_integral);
  return out;
}

}  // namespace blockwork::internal
