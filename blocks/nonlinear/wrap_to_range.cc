#include <blockwork/blocks/nonlinear/wrap_to_range.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <string>

namespace blockwork {

using block_checks::FormatDouble;

WrapToRange::WrapToRange(const Vector& low, const Vector& high, std::string name, bool zero_crossings)
    : StairTracker(std::move(name)), low_(low), high_(high), zero_crossings_(zero_crossings) {
  const std::string kind = "WrapToRange";
  const int n = static_cast<int>(low_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "low", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckVectorSize(kind, this->name(), "high", high_, n);
  block_checks::CheckFinite(kind, this->name(), "low", low_);
  block_checks::CheckFinite(kind, this->name(), "high", high_);
  for (int i = 0; i < n; ++i) {
    if (!(high_[i] > low_[i]))
      block_checks::Throw(kind, this->name(), "high", block_checks::FormatVector(high_),
                          "high > low entrywise, but high[" + std::to_string(i) + "] = " + FormatDouble(high_[i]) +
                              " <= low[" + std::to_string(i) + "] = " + FormatDouble(low_[i]));
  }
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &WrapToRange::CalcY);
  if (!zero_crossings_) return;
  DeclareStairWitnesses(u_, {low_, high_ - low_, 0.0, 1.0, [](double v) { return std::floor(v); }});
}

WrapToRange::WrapToRange(double low, double high, int size, std::string name, bool zero_crossings)
    : WrapToRange(block_checks::Repeated("WrapToRange", name, low, size),
                  block_checks::Repeated("WrapToRange", name, high, size), name, zero_crossings) {}

void WrapToRange::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) {
    const double range = high_[i] - low_[i];
    double w = u(i) - range * std::floor((u(i) - low_[i]) / range);
    if (!(w < high_[i]) || w < low_[i]) w = low_[i];  // rounding at the ends of the range
    y(i) = w;
  }
}

}  // namespace blockwork
