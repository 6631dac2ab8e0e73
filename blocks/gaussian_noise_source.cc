#include <blockwork/blocks/gaussian_noise_source.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/splitmix.h>

#include <cmath>

namespace blockwork {

namespace {

// SplitMix64 (framework/splitmix.h) turns counters into independent-looking uniforms.
constexpr auto Mix = SplitMix64;

// Uniform in [0, 1) from the top 53 bits.
double Uniform(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

Vector CheckedStd(const std::string& name, const Vector& std_dev) {
  if (std_dev.size() == 0) {
    block_checks::Throw("GaussianNoiseSource", name, "std", "empty", "at least one entry");
  }
  block_checks::CheckNonNegative("GaussianNoiseSource", name, "std", std_dev);
  return std_dev;
}

Vector BroadcastStd(const std::string& name, double std_dev, int size) {
  block_checks::CheckSize("GaussianNoiseSource", name, "size", size);
  block_checks::CheckNonNegative("GaussianNoiseSource", name, "std", std_dev);
  return Vector::Constant(size, std_dev);
}

}  // namespace

double GaussianNoiseSource::StandardNormal(std::uint64_t seed, std::uint64_t k, std::uint64_t i) {
  const std::uint64_t key = Mix(Mix(Mix(seed) ^ k) ^ i);
  const double u1 = 1.0 - Uniform(Mix(key ^ 0x1ULL));  // (0, 1]: log is finite
  const double u2 = Uniform(Mix(key ^ 0x2ULL));
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

GaussianNoiseSource::GaussianNoiseSource(const Vector& std_dev, double period, std::uint64_t seed,
                                         std::string name, double offset)
    : LeafSystem(std::move(name)), size_(static_cast<int>(std_dev.size())), period_(period),
      offset_(offset), seed_(seed) {
  const std::string kind = "GaussianNoiseSource";
  CheckedStd(this->name(), std_dev);
  block_checks::CheckPositive(kind, this->name(), "period", period_);
  block_checks::CheckNonNegative(kind, this->name(), "offset", offset_);
  std_ = DeclareNumericParameter("std", std_dev);
  DeclareDiscreteState(Vector::Zero(size_));
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &GaussianNoiseSource::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &GaussianNoiseSource::Update);
}

GaussianNoiseSource::GaussianNoiseSource(double std_dev, int size, double period, std::uint64_t seed,
                                         std::string name, double offset)
    : GaussianNoiseSource(BroadcastStd(name, std_dev, size), period, seed, name, offset) {}

std::unique_ptr<GaussianNoiseSource> GaussianNoiseSource::FromPowerSpectralDensity(
    const Vector& psd, double period, std::uint64_t seed, std::string name, double offset) {
  block_checks::CheckNonNegative("GaussianNoiseSource", name, "psd", psd);
  block_checks::CheckPositive("GaussianNoiseSource", name, "period", period);
  const Vector std_dev = (psd / period).cwiseSqrt();
  return std::make_unique<GaussianNoiseSource>(std_dev, period, seed, std::move(name), offset);
}

void GaussianNoiseSource::CalcY(const Context& context, VectorRef y) const {
  y = context.discrete_state();
}

void GaussianNoiseSource::Update(const Context& context, VectorRef next) const {
  // Sample times are offset + k*period; recover k exactly by rounding.
  const double k_real = std::round((context.time() - offset_) / period_);
  const std::uint64_t k = k_real > 0.0 ? static_cast<std::uint64_t>(k_real) : 0;
  const ConstVectorMap std_dev = context.numeric_parameter(std_);
  for (int i = 0; i < size_; ++i) {
    next[i] = std_dev[i] * StandardNormal(seed_, k, static_cast<std::uint64_t>(i));
  }
}

}  // namespace blockwork
