#include <blockwork/framework/internal/event_schedule.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/internal/config_checks.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace blockwork::internal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double SampleTime(double period, double offset, long k) { return offset + static_cast<double>(k) * period; }

// Sample indices stay below this (far below LONG_MAX, so k + 1 never overflows).
constexpr double kMaxSampleIndex = 4e18;

// The first sample index k with offset + k * period >= t0 (k < kMaxSampleIndex:
// the caller checked).
long FirstSample(double t0, double period, double offset) {
  if (t0 <= offset) return 0L;
  long k = static_cast<long>(std::ceil((t0 - offset) / period));
  while (k > 0 && SampleTime(period, offset, k - 1) >= t0) --k;
  while (SampleTime(period, offset, k) < t0) ++k;
  return k;
}
}  // namespace

EventSchedule::EventSchedule(const System& system) : leaves_(system.leaves()) {
  const auto& leaves = leaves_;
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k) {
    const LeafSystem& leaf = *leaves[k];
    const auto& ups = leaf.periodic_discrete_updates();
    for (int i = 0; i < static_cast<int>(ups.size()); ++i) {
      const LeafSystem::EventTiming& u = ups[i];
      updates_.push_back({k, &LeafSystemAccess::discrete_update(leaf, i), u, 0, u.offset});
    }
    const auto& pubs = leaf.publish_events();
    for (int i = 0; i < static_cast<int>(pubs.size()); ++i) {
      const LeafSystem::EventTiming& p = pubs[i];
      const bool per_step = p.period == 0;
      publishes_.push_back({k, &LeafSystemAccess::publish(leaf, i), p, per_step, 0, per_step ? kInf : p.offset});
      if (!per_step) has_periodic_publishes_ = true;
    }
    const auto& wits = leaf.witness_functions();
    for (int i = 0; i < static_cast<int>(wits.size()); ++i) {
      const int direction = wits[i].direction == CrossingDirection::kRising    ? 1
                            : wits[i].direction == CrossingDirection::kFalling ? -1
                                                                               : 0;
      witnesses_.push_back({k, &wits[i], &LeafSystemAccess::witness_guard(leaf, i),
                            &LeafSystemAccess::witness_handler(leaf, i), direction});
    }
    breakpoints_.insert(breakpoints_.end(), leaf.time_breakpoints().begin(), leaf.time_breakpoints().end());
  }
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
}

std::string EventSchedule::Describe(const char* kind, int leaf, const LeafSystem::EventTiming& timing) const {
  return std::string(kind) + " of block '" + leaves_[leaf]->path_name() + "' (period " + Num(timing.period) +
         ", offset " + Num(timing.offset) + ")";
}

void EventSchedule::ThrowStuck(const char* kind, int leaf, const LeafSystem::EventTiming& timing, double t) const {
  const double resolution = std::nextafter(t, kInf) - t;
  throw Error("Simulator: the " + Describe(kind, leaf, timing) + " cannot advance past t = " + Num(t) +
              ": its next sample time rounds to t itself; the period is below the time resolution there (" +
              Num(resolution, 3) + ")");
}

void EventSchedule::Reset(double t0) {
  auto check = [&](const char* kind, int leaf, const LeafSystem::EventTiming& timing) {
    if (t0 > timing.offset && (t0 - timing.offset) / timing.period >= kMaxSampleIndex)
      throw Error("Simulator: the " + Describe(kind, leaf, timing) + " cannot be counted to t = " + Num(t0) +
                  ": its sample index there would be " + Num((t0 - timing.offset) / timing.period, 3) +
                  " (the period is far too small for this time)");
  };
  for (const Update& u : updates_) check("periodic discrete update", u.leaf, u.timing);
  for (const Publish& p : publishes_)
    if (!p.per_step) check("periodic publish", p.leaf, p.timing);
  for (Update& u : updates_) {
    u.k = FirstSample(t0, u.timing.period, u.timing.offset);
    u.next = SampleTime(u.timing.period, u.timing.offset, u.k);
  }
  for (Publish& p : publishes_) {
    if (p.per_step) continue;
    p.k = FirstSample(t0, p.timing.period, p.timing.offset);
    p.next = SampleTime(p.timing.period, p.timing.offset, p.k);
  }
  next_breakpoint_ = static_cast<std::size_t>(
      std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t0) - breakpoints_.begin());
}

double EventSchedule::NextEventTime(bool with_dense_output) const {
  double t = kInf;
  for (const Update& u : updates_) t = std::min(t, u.next);
  if (next_breakpoint_ < breakpoints_.size()) t = std::min(t, breakpoints_[next_breakpoint_]);
  if (!with_dense_output)  // without dense output, periodic publishes are event times too
    for (const Publish& p : publishes_) t = std::min(t, p.next);
  return t;
}

bool EventSchedule::PassBreakpoints(double t) {
  if (!(next_breakpoint_ < breakpoints_.size() && breakpoints_[next_breakpoint_] <= t)) return false;
  while (next_breakpoint_ < breakpoints_.size() && breakpoints_[next_breakpoint_] <= t) ++next_breakpoint_;
  return true;
}

void EventSchedule::CheckFirings(double t, double t_final, long max_events) const {
  auto check = [&](const char* kind, int leaf, const LeafSystem::EventTiming& timing, double next) {
    if (!(next <= t_final)) return;
    const double firings = std::floor((t_final - std::max(next, t)) / timing.period) + 1;
    if (firings > static_cast<double>(max_events))
      throw Error("Simulator: the " + Describe(kind, leaf, timing) + " would fire " +
                  (std::isfinite(firings) ? Num(firings, 3) : std::string("more than 1.8e+308")) +
                  " times from t = " + Num(t) + " to " + Num(t_final) + ", more than SimulatorConfig.max_events = " +
                  std::to_string(max_events) + " (a period this small would take forever; raise max_events if it "
                  "is meant)");
  };
  for (const Update& u : updates_) check("periodic discrete update", u.leaf, u.timing, u.next);
  for (const Publish& p : publishes_)
    if (!p.per_step) check("periodic publish", p.leaf, p.timing, p.next);
}

void EventSchedule::Advance(Update& u, double t) const {
  ++u.k;
  u.next = SampleTime(u.timing.period, u.timing.offset, u.k);
  if (!(u.next > t)) ThrowStuck("periodic discrete update", u.leaf, u.timing, t);
}

void EventSchedule::Advance(Publish& p, double t) const {
  ++p.k;
  p.next = SampleTime(p.timing.period, p.timing.offset, p.k);
  if (!(p.next > t)) ThrowStuck("periodic publish", p.leaf, p.timing, t);
}

std::vector<int> EventSchedule::root_directions() const {
  std::vector<int> d;
  for (const Witness& w : witnesses_) d.push_back(w.direction);
  return d;
}

}  // namespace blockwork::internal
