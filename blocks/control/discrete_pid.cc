#include <blockwork/blocks/control/discrete_pid.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/control/pid_parameters.h>

#include <algorithm>

namespace blockwork {

namespace {
constexpr const char* kKind = "DiscretePid";


// State layout: six blocks of n, then the "started" flag.
enum Block { kY = 0, kI = 1, kEPrev = 2, kVPrev = 3, kF = 4, kDPrev = 5 };
}  // namespace

const char* to_string(DiscretePidAntiWindup anti_windup) {
  switch (anti_windup) {
    case DiscretePidAntiWindup::kNone: return "none";
    case DiscretePidAntiWindup::kClamping: return "clamping";
    case DiscretePidAntiWindup::kBackCalculation: return "back_calculation";
  }
  return "unknown";
}

DiscretePidAntiWindup ParseDiscretePidAntiWindup(const std::string& kind, const std::string& name,
                                                 const std::string& text) {
  for (auto a : {DiscretePidAntiWindup::kNone, DiscretePidAntiWindup::kClamping,
                 DiscretePidAntiWindup::kBackCalculation}) {
    if (text == to_string(a)) return a;
  }
  block_checks::Throw(kind, name, "anti_windup", "'" + text + "'", "one of none, clamping, back_calculation");
}

DiscretePid::DiscretePid(const Vector& kp, const Vector& ki, const Vector& kd, double period, std::string name,
                         Options options)
    : LeafSystem(std::move(name)), size_(static_cast<int>(kp.size())), kp_(kp), ki_(ki), kd_(kd),
      n_(options.filter_coefficient), period_(period), offset_(options.offset), method_(options.method),
      anti_windup_(options.anti_windup) {
  const std::string& me = this->name();
  internal::CheckPidGains(kKind, me, kp_, ki_, kd_);
  const int n = size_;
  block_checks::CheckPositive(kKind, me, "period", period_);
  block_checks::CheckNonNegative(kKind, me, "offset", offset_);
  if (to_string(method_) == std::string("unknown"))
    block_checks::Throw(kKind, me, "method", std::to_string(static_cast<int>(method_)),
                        "one of forward_euler, backward_euler, trapezoidal");
  if (to_string(anti_windup_) == std::string("unknown"))
    block_checks::Throw(kKind, me, "anti_windup", std::to_string(static_cast<int>(anti_windup_)),
                        "one of none, clamping, back_calculation");
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "filter_coefficient", n_, n);
  block_checks::CheckPositive(kKind, me, "filter_coefficient", n_);
  if (method_ == DiscreteIntegrationMethod::kForwardEuler) {
    for (int i = 0; i < n_.size(); ++i) {
      if (!(n_[i] * period_ < 2.0))
        block_checks::Throw(kKind, me, "filter_coefficient", block_checks::FormatVector(n_),
                            "filter_coefficient * period < 2 with method forward_euler (a stable filter; period " +
                                block_checks::FormatDouble(period_) + ")");
    }
  }
  const bool back = anti_windup_ == DiscretePidAntiWindup::kBackCalculation;
  if (back && options.kb.size() == 0)
    block_checks::Throw(kKind, me, "kb", "not given", "back-calculation gains with anti_windup back_calculation");
  if (!back && options.kb.size() != 0)
    block_checks::Throw(kKind, me, "kb", block_checks::FormatVector(options.kb),
                        "no kb unless anti_windup is back_calculation (it is " + std::string(to_string(anti_windup_)) +
                            ")");
  internal::PidLimits checked =
      internal::CheckPidLimits(kKind, me, n, options.kb, options.lower, options.upper, options.initial_integral);
  kb_ = std::move(checked.kb);
  lower_ = std::move(checked.lower);
  upper_ = std::move(checked.upper);
  const Vector& i0 = checked.initial_integral;

  Vector x0 = Vector::Zero(6 * n + 1);
  x0.segment(kY * n, n) = i0.cwiseMax(lower_).cwiseMin(upper_);
  x0.segment(kI * n, n) = i0;
  DeclareDiscreteState(x0);
  e_ = DeclareInputPort("e", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &DiscretePid::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &DiscretePid::Update);
}

DiscretePid::DiscretePid(double kp, double ki, double kd, int size, double period, std::string name,
                         Options options)
    : DiscretePid(block_checks::Repeated(kKind, name, kp, size), Vector::Constant(std::max(size, 0), ki),
                  Vector::Constant(std::max(size, 0), kd), period, name, std::move(options)) {}

ConstVectorMap DiscretePid::initial_integral() const {
  return ConstVectorMap(default_discrete_state().data() + kI * size_, size_);
}

Vector DiscretePid::integral(const Context& context) const {
  return block_checks::OwnContext(*this, context).discrete_state().segment(kI * size_, size_);
}

void DiscretePid::CalcY(const Context& context, VectorRef y) const {
  y = context.discrete_state().segment(kY * size_, size_);
}

void DiscretePid::Update(const Context& context, VectorRef next) const {
  const ConstVectorMap x = context.discrete_state();
  const ConstVectorMap e = context.input(e_);
  const int n = size_;
  const double T = period_;
  const bool started = x[6 * n] != 0.0;
  const bool filtered = n_.size() != 0;
  for (int i = 0; i < n; ++i) {
    const auto at = [&](Block b) { return x[b * n + i]; };
    const double ek = e[i];
    double d = 0.0, f = filtered ? kd_[i] * ek : 0.0, base = at(kI);
    const double a = ki_[i] * ek;  // the integrator's input without anti-windup
    double c = 0.0;                // the weight of v_k in I_k (0: v_k enters I_{k+1} only)
    if (started) {
      const double d_prev = at(kDPrev), f_prev = at(kF), v_prev = at(kVPrev);
      if (!filtered) {
        d = kd_[i] * (ek - at(kEPrev)) / T;
      } else {
        const double N = n_[i];
        switch (method_) {
          case DiscreteIntegrationMethod::kForwardEuler:
            f = f_prev + T * d_prev;
            d = N * (kd_[i] * ek - f);
            break;
          case DiscreteIntegrationMethod::kBackwardEuler:
            d = N * (kd_[i] * ek - f_prev) / (1.0 + N * T);
            f = f_prev + T * d;
            break;
          case DiscreteIntegrationMethod::kTrapezoidal:
            d = N * (kd_[i] * ek - f_prev - 0.5 * T * d_prev) / (1.0 + 0.5 * N * T);
            f = f_prev + 0.5 * T * (d + d_prev);
            break;
        }
      }
      // I_k = base + c v_k: the part known before this tick, and the weight of v_k.
      switch (method_) {
        case DiscreteIntegrationMethod::kForwardEuler: base = at(kI) + T * v_prev; break;
        case DiscreteIntegrationMethod::kBackwardEuler:
          base = at(kI);
          c = T;
          break;
        case DiscreteIntegrationMethod::kTrapezoidal:
          base = at(kI) + 0.5 * T * v_prev;
          c = 0.5 * T;
          break;
      }
    }
    double integral = base + c * a;
    const double p = kp_[i] * ek;
    double u = p + integral + d;
    double v = a;
    switch (anti_windup_) {
      case DiscretePidAntiWindup::kNone: break;
      case DiscretePidAntiWindup::kBackCalculation: {
        const double gain = c * kb_[i];  // 0 at the first tick and for forward_euler: explicit
        if (gain > 0.0) {
          double solved = u;
          if (u > upper_[i]) solved = upper_[i] + (u - upper_[i]) / (1.0 + gain);
          else if (u < lower_[i]) solved = lower_[i] + (u - lower_[i]) / (1.0 + gain);
          integral -= u - solved;
          u = solved;
        }
        v = a + kb_[i] * (std::min(std::max(u, lower_[i]), upper_[i]) - u);
        break;
      }
      case DiscretePidAntiWindup::kClamping: {
        const double excess = u - std::min(std::max(u, lower_[i]), upper_[i]);
        if (a * excess > 0.0) {
          v = 0.0;
          integral = base;
          u = p + integral + d;
        }
        break;
      }
    }
    next[kY * n + i] = std::min(std::max(u, lower_[i]), upper_[i]);
    next[kI * n + i] = integral;
    next[kEPrev * n + i] = ek;
    next[kVPrev * n + i] = v;
    next[kF * n + i] = f;
    next[kDPrev * n + i] = d;
  }
  next[6 * n] = 1.0;
}

}  // namespace blockwork
