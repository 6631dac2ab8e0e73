#include <blockwork/framework/internal/zeno_guard.h>

#include <blockwork/framework/internal/config_checks.h>

#include <algorithm>

namespace blockwork::internal {

namespace {
std::string Short(double v) { return Num(v, 3); }  // intervals and rates in messages

const char* kEndsIt =
    "give the model a mode that ends the accumulation (e.g. a resting state when the impact speed is below "
    "a threshold)";
}  // namespace

ZenoGuard::ZenoGuard(int num_witnesses, double relative_interval)
    : history_(num_witnesses), relative_interval_(relative_interval) {}

void ZenoGuard::Reset(double t0) {
  std::fill(history_.begin(), history_.end(), History{});
  t0_ = t0;
}

ZenoGuard::Crossing ZenoGuard::Record(int j, double t) {
  History& h = history_[j];
  Crossing c{};
  c.first = h.count == 0;
  c.interval = c.first ? t - t0_ : t - h.last;
  c.previous = h.previous_interval;
  ++h.count;
  h.last = t;
  h.previous_interval = c.interval;
  if (h.count % kWindow == 0) {
    h.mark_old = h.mark_new;
    h.mark_new = t;
  }
  c.count = h.count;
  c.tau = relative_interval_ * (t - t0_);
  h.short_run = (!c.first && c.interval < c.tau) ? h.short_run + 1 : 0;
  // A witness with a long history whose last two intervals are not shorter
  // than its recent mean fires at a steady rate: short against t - t0, but
  // not accumulating.
  bool steady = false;
  if (h.short_run >= 2 && h.count >= 2 * kWindow) {
    const long window = h.count - (h.count / kWindow - 1) * kWindow;  // crossings since mark_old
    const double mean = (t - h.mark_old) / static_cast<double>(window);
    steady = c.previous + c.interval >= kSteadyFraction * 2.0 * mean;
  }
  c.accumulates = relative_interval_ > 0 && h.short_run >= 2 && !steady;
  return c;
}

std::string ZenoGuard::AccumulationMessage(const std::string& who, const Crossing& c, double t) const {
  return who + " fired 3 times within " + Short(c.previous + c.interval) + " s up to t = " + Num(t) +
         " (intervals " + Short(c.previous) + " s and " + Short(c.interval) +
         " s, both below SimulatorConfig.zeno_relative_interval = " + Short(relative_interval_) + " times the " +
         Short(t - t0_) + " s simulated = " + Short(c.tau) + " s; crossing " + std::to_string(c.count) +
         " of this witness since t = " + Num(t0_) +
         "): the events accumulate (Zeno behaviour) faster than the integrator can locate them, and past this "
         "point it misses crossings or reports false ones. To simulate on, " + kEndsIt +
         "; else stop before this time (zeno_relative_interval = 0 disables this check)";
}

std::string ZenoGuard::DirectionMessage(const std::string& who, const Crossing& c, double t, bool falling,
                                        double rate) const {
  return who + " reported a " + (falling ? "falling" : "rising") + " crossing at t = " + Num(t) +
         ", but its guard is " + (falling ? "rising" : "falling") + " there (rate " + Short(rate) +
         " per s along the trajectory): the crossing is an artifact of the integration error, not an event "
         "(crossing " + std::to_string(c.count) + " of this witness since t = " + Num(t0_) +
         (c.first ? "" : ", " + Short(c.interval) + " s after the previous one") +
         "). The guard moves less between its events than the integrator resolves. If the events accumulate "
         "(Zeno behaviour), " + kEndsIt + "; else tighten atol/rtol (check_crossing_direction = false disables "
         "this check)";
}

}  // namespace blockwork::internal
