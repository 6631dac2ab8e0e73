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
  // One witness per finite limit: g = sign * (u_i - limit) falls through zero
  // when u_i leaves the range (sign +1 below the lower limit, -1 above the upper).
  auto declare = [&](int i, const char* suffix, double limit, double sign, const char* what) {
    if (!std::isfinite(limit)) return;
    DeclareWitnessFunction(
        "u" + std::to_string(i) + suffix, CrossingDirection::kFalling, Feedthrough::On({u}),
        [u, i, limit, sign](const Context& c) { return sign * (c.input(u)(i) - limit); },
        [u, i, limit, what](Context& c) {
          return EventStatus::ReachedTermination(Entry(i) + " = " + FormatDouble(c.input(u)(i)) + what +
                                                 FormatDouble(limit));
        });
  };
  for (int i = 0; i < n; ++i) {
    declare(i, "_below", lower_[i], 1.0, " fell below the lower limit ");
    declare(i, "_above", upper_[i], -1.0, " rose above the upper limit ");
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
