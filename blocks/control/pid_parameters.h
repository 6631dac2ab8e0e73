// The parameters PidController and DiscretePid share (gains, back-calculation
// gains, output limits, initial integral), checked by one function each so
// both blocks reject the same values with the same messages.
#pragma once

#include <blockwork/framework/types.h>

#include <string>

namespace blockwork::internal {

/// The optional per-entry parameters of a PID, filled in: kb 0, lower -inf,
/// upper +inf, initial_integral 0 where not given.
struct PidLimits {
  Vector kb, lower, upper, initial_integral;
};

/// Throws (in block_checks' form, naming `kind` and `name`) unless kp has
/// 1..limits::kMaxVectorSize entries, ki and kd as many, all finite.
void CheckPidGains(const std::string& kind, const std::string& name, const Vector& kp, const Vector& ki,
                   const Vector& kd);

/// Checks kb (>= 0), lower and upper (no NaN, lower <= upper; ±inf for none)
/// and initial_integral (finite), each empty (not given) or of size n, and
/// returns them filled in.
PidLimits CheckPidLimits(const std::string& kind, const std::string& name, int n, const Vector& kb,
                         const Vector& lower, const Vector& upper, const Vector& initial_integral);

}  // namespace blockwork::internal
