#include <blockwork/blocks/sources/pulse_generator.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <map>
#include <utility>

namespace blockwork {

namespace {
const char kKind[] = "PulseGenerator";

// The sample time of the simulator's periodic events, with the same arithmetic.
double EdgeTime(double offset, long k, double period) { return offset + static_cast<double>(k) * period; }
}  // namespace

PulseGenerator::PulseGenerator(const Vector& amplitude, const Vector& period, const Vector& pulse_width,
                               const Vector& phase_delay, std::string name)
    : LeafSystem(std::move(name)),
      amplitude_(amplitude),
      period_(period),
      pulse_width_(pulse_width),
      phase_delay_(phase_delay) {
  const std::string& me = this->name();
  if (amplitude_.size() == 0) block_checks::Throw(kKind, me, "amplitude", "empty", "at least one entry");
  block_checks::CheckSize(kKind, me, "amplitude", static_cast<int>(amplitude_.size()));
  const int n = size();
  block_checks::CheckVectorSize(kKind, me, "period", period_, n);
  block_checks::CheckVectorSize(kKind, me, "pulse_width", pulse_width_, n);
  block_checks::CheckVectorSize(kKind, me, "phase_delay", phase_delay_, n);
  block_checks::CheckFinite(kKind, me, "amplitude", amplitude_);
  block_checks::CheckPositive(kKind, me, "period", period_);
  block_checks::CheckNonNegative(kKind, me, "phase_delay", phase_delay_);
  falling_offset_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double w = pulse_width_[i];
    if (!(w > 0.0 && w < 1.0)) {
      block_checks::Throw(kKind, me, "pulse_width", block_checks::FormatVector(pulse_width_),
                          "fractions of the period in (0, 1) (not percentages), but pulse_width[" +
                              std::to_string(i) + "] = " + block_checks::FormatDouble(w));
    }
    falling_offset_[i] = phase_delay_[i] + w * period_[i];
    if (!(falling_offset_[i] > phase_delay_[i] && falling_offset_[i] < phase_delay_[i] + period_[i])) {
      block_checks::Throw(kKind, me, "pulse_width", block_checks::FormatVector(pulse_width_),
                          "a pulse of a duration that the time resolution at phase_delay[" + std::to_string(i) +
                              "] = " + block_checks::FormatDouble(phase_delay_[i]) +
                              " can tell from 0 and from the period");
    }
  }
  Vector initial(n);
  WriteLevels(0.0, initial);
  DeclareDiscreteState(initial);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &PulseGenerator::CalcY);
  DeclareEdges(true);
  DeclareEdges(false);
  // The level at the start time, which need not be 0.
  DeclareInitializationEvent(
      [this](Context& context) { WriteLevels(context.time(), context.get_mutable_discrete_state()); });
}

PulseGenerator::PulseGenerator(double amplitude, double period, double pulse_width, double phase_delay, int size,
                               std::string name)
    : PulseGenerator(block_checks::Repeated(kKind, name, amplitude, size),
                     block_checks::Repeated(kKind, name, period, size),
                     block_checks::Repeated(kKind, name, pulse_width, size),
                     block_checks::Repeated(kKind, name, phase_delay, size), name) {}

void PulseGenerator::DeclareEdges(bool rising) {
  // One update per distinct (period, offset): a vector of equal timings costs two events per period, not 2n.
  std::map<std::pair<double, double>, std::vector<int>> by_timing;
  for (int i = 0; i < size(); ++i)
    by_timing[{period_[i], rising ? phase_delay_[i] : falling_offset_[i]}].push_back(i);
  for (auto& [timing, entries] : by_timing) {
    const std::size_t g = groups_.size();
    groups_.push_back({std::move(entries), rising});
    DeclarePeriodicDiscreteUpdate(timing.first, timing.second, [this, g](const Context&, VectorRef next) {
      const EdgeGroup& group = groups_[g];
      for (int i : group.entries) next[i] = group.rising ? amplitude_[i] : 0.0;
    });
  }
}

bool PulseGenerator::High(int i, double t) const {
  const double p = period_[i], r = phase_delay_[i];
  if (!(t >= r)) return false;
  const double periods = std::floor((t - r) / p);
  if (!(periods < 4e18)) return false;  // beyond what the simulator counts (it throws first)
  // The last rising edge r + k p <= t, in the simulator's arithmetic.
  long k = static_cast<long>(periods);
  while (k > 0 && EdgeTime(r, k, p) > t) --k;
  while (EdgeTime(r, k + 1, p) <= t) ++k;
  return t < EdgeTime(falling_offset_[i], k, p);
}

void PulseGenerator::WriteLevels(double t, VectorRef x) const {
  for (int i = 0; i < size(); ++i) x[i] = High(i, t) ? amplitude_[i] : 0.0;
}

Vector PulseGenerator::ValueAt(double t) const {
  Vector y(size());
  WriteLevels(t, y);
  return y;
}

void PulseGenerator::CalcY(const Context& context, VectorRef y) const { y = context.discrete_state(); }

}  // namespace blockwork
