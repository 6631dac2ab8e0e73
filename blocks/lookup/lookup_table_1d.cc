#include <blockwork/blocks/lookup/lookup_table_1d.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <algorithm>
#include <cmath>

namespace blockwork {

namespace internal {

LookupSegment FindLookupSegment(const Vector& b, double u, bool clamp) {
  const Eigen::Index k = b.size();
  // The first interior breakpoint above u ends the segment (upper_bound: u
  // on a breakpoint starts the segment that begins there, so t = 0 there).
  const double* interior = b.data() + 1;
  const Eigen::Index j = std::upper_bound(interior, b.data() + k - 1, u) - interior;
  double t = (u - b[j]) / (b[j + 1] - b[j]);
  if (clamp) t = std::clamp(t, 0.0, 1.0);
  return {j, t};
}

void CheckBreakpoints(const std::string& kind, const std::string& name, const std::string& param,
                      const Vector& b) {
  if (b.size() < 2) {
    block_checks::Throw(kind, name, param, b.size() == 0 ? "empty" : block_checks::FormatVector(b),
                        "at least 2 breakpoints");
  }
  block_checks::CheckFinite(kind, name, param, b);
  for (Eigen::Index j = 1; j < b.size(); ++j) {
    if (!(b[j] > b[j - 1])) {
      block_checks::Throw(kind, name, param, block_checks::FormatVector(b),
                          "strictly increasing entries, but entry " + std::to_string(j) + " = " +
                              block_checks::FormatDouble(b[j]) + " <= entry " + std::to_string(j - 1) + " = " +
                              block_checks::FormatDouble(b[j - 1]));
    }
  }
}

}  // namespace internal

LookupTable1D::LookupTable1D(const Vector& breakpoints, const Vector& values, std::string name,
                             LookupTableOptions options, int size)
    : LeafSystem(std::move(name)), breakpoints_(breakpoints), values_(values),
      out_of_range_(options.out_of_range), zero_crossings_(options.zero_crossings), size_(size) {
  const std::string kind = "LookupTable1D";
  internal::CheckBreakpoints(kind, this->name(), "breakpoints", breakpoints_);
  block_checks::CheckVectorSize(kind, this->name(), "values", values_, static_cast<int>(breakpoints_.size()));
  block_checks::CheckFinite(kind, this->name(), "values", values_);
  block_checks::CheckSize(kind, this->name(), "size", size_);
  const bool clamp = out_of_range_ == LookupOutOfRange::kClamp;
  // The breakpoints where the slope jumps: all with kClamp, the interior ones with kExtrapolate.
  const int k = static_cast<int>(breakpoints_.size());
  const int first = clamp ? 0 : 1, last = clamp ? k - 1 : k - 2;
  const long long witnesses = zero_crossings_ ? static_cast<long long>(size_) * std::max(0, last - first + 1) : 0;
  if (witnesses > limits::kMaxWitnesses) {
    block_checks::Throw(kind, this->name(), "zero_crossings",
                        "on with " + std::to_string(witnesses) + " witnesses (size times breakpoints)",
                        "at most " + std::to_string(limits::kMaxWitnesses) +
                            " (limits::kMaxWitnesses); switch zero_crossings off");
  }

  u_ = DeclareInputPort("u", size_);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::On({u_}), &LookupTable1D::CalcY);
  if (!zero_crossings_) return;
  for (int i = 0; i < size_; ++i) {
    for (int j = first; j <= last; ++j)
      DeclareInputLevelWitness("u" + std::to_string(i) + "_breakpoint" + std::to_string(j), u_, i, breakpoints_[j]);
  }
}

void LookupTable1D::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  const bool clamp = out_of_range_ == LookupOutOfRange::kClamp;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const internal::LookupSegment s = internal::FindLookupSegment(breakpoints_, u[i], clamp);
    y[i] = (1.0 - s.t) * values_[s.j] + s.t * values_[s.j + 1];
  }
}

}  // namespace blockwork
