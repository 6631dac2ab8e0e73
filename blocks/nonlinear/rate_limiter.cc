#include <blockwork/blocks/nonlinear/rate_limiter.h>

#include <blockwork/blocks/block_checks.h>

#include <string>

namespace blockwork {

RateLimiter::RateLimiter(const Vector& rising_rate, const Vector& falling_rate, const Vector& tau,
                         std::string name, Options options)
    : LeafSystem(std::move(name)), rising_(rising_rate), falling_(falling_rate), tau_(tau),
      zero_crossings_(options.zero_crossings) {
  const std::string kind = "RateLimiter";
  const int n = static_cast<int>(rising_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "rising_rate", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckVectorSize(kind, this->name(), "falling_rate", falling_, n);
  block_checks::CheckVectorSize(kind, this->name(), "tau", tau_, n);
  block_checks::CheckPositive(kind, this->name(), "rising_rate", rising_);
  block_checks::CheckPositive(kind, this->name(), "falling_rate", falling_);
  block_checks::CheckPositive(kind, this->name(), "tau", tau_);
  Vector y0 = options.initial_value.size() == 0 ? Vector::Zero(n) : options.initial_value;
  block_checks::CheckVectorSize(kind, this->name(), "initial_value", y0, n);
  block_checks::CheckFinite(kind, this->name(), "initial_value", y0);

  DeclareContinuousState(y0);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareStateOutputPort("y", 0, n);
  if (!zero_crossings_) return;
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double tau_i = tau_[i], rise = rising_[i], fall = falling_[i];
    DeclareSwitchWitness(
        "y" + std::to_string(i) + "_rising", CrossingDirection::kBoth, Feedthrough::On({u}),
        [u, i, tau_i, rise](const Context& c) { return (c.input(u)(i) - c.continuous_state()(i)) / tau_i - rise; });
    DeclareSwitchWitness(
        "y" + std::to_string(i) + "_falling", CrossingDirection::kBoth, Feedthrough::On({u}),
        [u, i, tau_i, fall](const Context& c) { return (c.input(u)(i) - c.continuous_state()(i)) / tau_i + fall; });
  }
}

RateLimiter::RateLimiter(double rising_rate, double falling_rate, double tau, int size, std::string name,
                         Options options)
    : RateLimiter(block_checks::Repeated("RateLimiter", name, rising_rate, size),
                  block_checks::Repeated("RateLimiter", name, falling_rate, size),
                  block_checks::Repeated("RateLimiter", name, tau, size), name, std::move(options)) {}

void RateLimiter::DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  derivatives = ((context.input(u_) - context.continuous_state()).cwiseQuotient(tau_))
                    .cwiseMax(-falling_)
                    .cwiseMin(rising_);
}

}  // namespace blockwork
