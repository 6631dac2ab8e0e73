// GaussianNoiseSource: band-limited white noise as a discrete-time source:
// i.i.d. Gaussian samples drawn at a fixed period and held between samples.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None (the output is the state)
//   state:        discrete x (size n), zeros before the first sample
//   parameters:   "std" (numeric, size n, >= 0; a sweep may change it),
//                 period > 0, offset >= 0, seed (fixed)
//   equations:    at t_k = offset + k*period:  x_i <- std_i * z(seed, k, i)
//                 y = x
// z(seed, k, i) is a standard normal computed from a counter-based hash of
// (seed, k, i) (SplitMix64 + Box-Muller), with k = round((t - offset)/period)
// from the context's time. So the block and the context carry no RNG
// state: the same seed gives the same sequence in every context, clone and
// run, a different seed a different one, and each sample is independent of
// how the simulation got there.
//
// Band-limited white noise of (two-sided) power spectral density S over a
// sample period h has std sqrt(S / h): see FromPowerSpectralDensity.
//
//   throws: size <= 0, std < 0 or not finite, period <= 0, offset < 0
// Used by the torque_sensor_noise ablations (docs/model.md §11: std 0.05 N m,
// 1 kHz, zero-order held, fixed seed).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <cstdint>
#include <memory>
#include <string>

namespace blockwork {

/// Band-limited white noise: seeded Gaussian samples at a fixed period, held (equations above).
class GaussianNoiseSource final : public LeafSystem {
 public:
  /// Entry i has standard deviation std_dev[i] (n = std_dev.size()). Throws
  /// blockwork::Error for an empty std_dev, an entry < 0 or not finite,
  /// period <= 0 or not finite, or offset < 0.
  GaussianNoiseSource(const Vector& std_dev, double period, std::uint64_t seed,
                      std::string name = "noise", double offset = 0.0);
  /// The same std on each of `size` entries; throws as above and for size <= 0.
  GaussianNoiseSource(double std_dev, int size, double period, std::uint64_t seed,
                      std::string name = "noise", double offset = 0.0);
  /// std_i = sqrt(psd_i / period) (Simulink's band-limited white noise).
  /// Throws for a psd entry < 0 or not finite and as the constructor does.
  static std::unique_ptr<GaussianNoiseSource> FromPowerSpectralDensity(
      const Vector& psd, double period, std::uint64_t seed, std::string name = "noise",
      double offset = 0.0);

  /// The output y, the held sample (no feedthrough).
  OutputPortIndex y() const { return y_; }
  /// The "std" parameter, which a context may change (a sweep).
  ParameterIndex std_parameter() const { return std_; }
  /// The sample period [s].
  double period() const { return period_; }
  /// The first sample time [s].
  double offset() const { return offset_; }
  /// The seed of z(seed, k, i).
  std::uint64_t seed() const { return seed_; }
  /// The output size n.
  int size() const { return size_; }
  /// The standard deviations the block was built with (the "std" parameter
  /// of a default context; a context may hold others).
  const Vector& std_dev() const { return default_numeric_parameter(std_); }

  /// The standard normal z(seed, k, i) used for sample k, entry i.
  static double StandardNormal(std::uint64_t seed, std::uint64_t k, std::uint64_t i);

 private:
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  int size_;
  double period_, offset_;
  std::uint64_t seed_;
  ParameterIndex std_;
  OutputPortIndex y_;
};

/// Simulink's name for the same block.
using BandLimitedNoise = GaussianNoiseSource;

}  // namespace blockwork
