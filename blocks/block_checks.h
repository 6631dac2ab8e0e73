// Construction-time validation shared by the primitive blocks.
//
// Every check throws blockwork::Error with one message form, so users and
// tests see the same shape everywhere:
//   "<Kind> '<name>': parameter '<param>' is <value>; expected <expectation>"
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/types.h>

#include <string>
#include <vector>

namespace blockwork {
/// Construction-time parameter checks shared by the primitive blocks; each
/// throws blockwork::Error in the one message form given above.
namespace block_checks {

/// "[1, 2, 3]" (at most 8 entries, then "..."). The vector checks below take any
/// column vector (a Vector, a fixed-size Eigen vector, a segment) without a copy.
std::string FormatVector(const Eigen::Ref<const Vector>& v);
/// "[1, 2, 3]", every entry.
std::string FormatInts(const std::vector<int>& v);
/// Shortest round-trip text of a double ("0.1", "-2", "inf").
std::string FormatDouble(double x);

/// Always throws blockwork::Error "Kind 'name': parameter 'param' is
/// value_text; expected expectation" (the one message form of every check).
[[noreturn]] void Throw(const std::string& kind, const std::string& name, const std::string& param,
                        const std::string& value_text, const std::string& expectation);

// Each Check below returns normally when its condition holds and otherwise
// throws through Throw, with `value` formatted as the value text.

/// 0 < size <= limits::kMaxVectorSize.
void CheckSize(const std::string& kind, const std::string& name, const std::string& param, int size);
/// Not empty and every entry in 1..limits::kMaxVectorSize.
void CheckSizes(const std::string& kind, const std::string& name, const std::string& param,
                const std::vector<int>& sizes);
/// Finite and > 0.
void CheckPositive(const std::string& kind, const std::string& name, const std::string& param,
                   double value);
/// Finite and >= 0.
void CheckNonNegative(const std::string& kind, const std::string& name, const std::string& param,
                      double value);
/// Every entry finite and > 0 (an empty vector passes).
void CheckPositive(const std::string& kind, const std::string& name, const std::string& param,
                   const Eigen::Ref<const Vector>& value);
/// Every entry finite and >= 0 (an empty vector passes).
void CheckNonNegative(const std::string& kind, const std::string& name, const std::string& param,
                      const Eigen::Ref<const Vector>& value);
/// Every entry finite (no NaN, no Inf).
void CheckFinite(const std::string& kind, const std::string& name, const std::string& param,
                 const Eigen::Ref<const Vector>& value);
/// Finite (no NaN, no Inf).
void CheckFinite(const std::string& kind, const std::string& name, const std::string& param,
                 double value);
/// Finite and >= minimum (CheckNonNegative is minimum 0).
void CheckAtLeast(const std::string& kind, const std::string& name, const std::string& param,
                  double value, double minimum);
/// >= 0, +inf allowed (a cap that +inf switches off); NaN and -inf are not.
void CheckNonNegativeOrInf(const std::string& kind, const std::string& name, const std::string& param,
                           double value);
/// Every entry exactly 0 or 1 (the diagonal of a selection matrix, a mask).
void CheckZeroOrOne(const std::string& kind, const std::string& name, const std::string& param,
                    const Eigen::Ref<const Vector>& value);
/// value.size() == expected.
void CheckVectorSize(const std::string& kind, const std::string& name, const std::string& param,
                     const Vector& value, int expected);
/// value.size() == expected or value is empty (an optional vector: empty
/// means "not given").
void CheckVectorSizeOrEmpty(const std::string& kind, const std::string& name, const std::string& param,
                            const Vector& value, int expected);
/// `size` copies of `value` (a scalar limit given for every entry), after
/// CheckSize(kind, name, "size", size).
Vector Repeated(const std::string& kind, const std::string& name, double value, int size);

/// Limits of a range block (Saturation, RangeStop): `lower` not empty,
/// `upper` of the same size, no NaN (±inf allowed: a one-sided limit) and
/// lower_i <= upper_i.
void CheckLimits(const std::string& kind, const std::string& name, const Vector& lower, const Vector& upper);

/// `context` if it is `self`'s own context, else `self`'s subsystem context
/// inside the root context `context` (accessors accept either). Throws
/// blockwork::Error, naming both systems, if `self` is not part of it.
const Context& OwnContext(const System& self, const Context& context);
/// Writable OwnContext, with the same lookup and error.
Context& OwnContext(const System& self, Context& context);

}  // namespace block_checks
}  // namespace blockwork
