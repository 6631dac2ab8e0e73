#include <blockwork/blocks/range_stop.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork {

using block_checks::FormatDouble;

namespace {
std::string Entry(int i) { return "u[" + std::to_string(i) + "]"; }
}  // namespace

RangeStop::RangeStop(const Vector& lower, const Vector& upper, std::string name)
    : LeafSystem(std::move(name)), lower_(lower), upper_(upper) {
  block_checks::CheckLimits("RangeStop", this->name(), lower_, upper_);
  const int n = static_cast<int>(lower_.size());
  u_ = DeclareInputPort("u", n);
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double lo = lower_[i], hi = upper_[i];
    if (std::isfinite(lo)) {
      DeclareWitnessFunction(
          "u" + std::to_string(i) + "_below", CrossingDirection::kFalling, Feedthrough::On({u}),
          [u, i, lo](const Context& c) { return c.input(u)(i) - lo; },
          [u, i, lo](Context& c) {
            return EventStatus::ReachedTermination(Entry(i) + " = " + FormatDouble(c.input(u)(i)) +
                                                   " fell below the lower limit " + FormatDouble(lo));
          });
    }
    if (std::isfinite(hi)) {
      DeclareWitnessFunction(
          "u" + std::to_string(i) + "_above", CrossingDirection::kFalling, Feedthrough::On({u}),
          [u, i, hi](const Context& c) { return hi - c.input(u)(i); },
          [u, i, hi](Context& c) {
            return EventStatus::ReachedTermination(Entry(i) + " = " + FormatDouble(c.input(u)(i)) +
                                                   " rose above the upper limit " + FormatDouble(hi));
          });
    }
  }
  DeclareInitializationEvent([this](Context& c) { return CheckInitial(c); });
}

RangeStop::RangeStop(double lower, double upper, int size, std::string name)
    : RangeStop(block_checks::Repeated("RangeStop", name, lower, size),
                block_checks::Repeated("RangeStop", name, upper, size), name) {}

EventStatus RangeStop::CheckInitial(Context& context) const {
  const ConstVectorMap u = context.input(u_);
  for (int i = 0; i < u.size(); ++i) {
    if (!(u(i) >= lower_[i] && u(i) <= upper_[i]))  // NaN is outside too
      return EventStatus::ReachedTermination(Entry(i) + " = " + FormatDouble(u(i)) + " is outside [" +
                                             FormatDouble(lower_[i]) + ", " + FormatDouble(upper_[i]) +
                                             "] at the initial time");
  }
  return EventStatus::DidNothing();
}

}  // namespace blockwork
