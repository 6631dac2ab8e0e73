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
// Spec: issue 2, "Primitive blocks"; used by closed-loop.md §11, ablation 6
// (torque_sensor_noise: std 0.05 N m, 1 kHz, zero-order held, fixed seed).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <cstdint>
#include <memory>
#include <string>

namespace blockwork {

class GaussianNoiseSource final : public LeafSystem {
 public:
  GaussianNoiseSource(const Vector& std_dev, double period, std::uint64_t seed,
                      std::string name = "noise", double offset = 0.0);
  /// The same std on each of `size` entries.
  GaussianNoiseSource(double std_dev, int size, double period, std::uint64_t seed,
                      std::string name = "noise", double offset = 0.0);
  /// std_i = sqrt(psd_i / period) (Simulink's band-limited white noise).
  static std::unique_ptr<GaussianNoiseSource> FromPowerSpectralDensity(
      const Vector& psd, double period, std::uint64_t seed, std::string name = "noise",
      double offset = 0.0);

  OutputPortIndex y() const { return y_; }
  ParameterIndex std_parameter() const { return std_; }
  double period() const { return period_; }
  double offset() const { return offset_; }
  std::uint64_t seed() const { return seed_; }
  int size() const { return size_; }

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

/// The name used by Simulink and issue 2 for the same block.
using BandLimitedNoise = GaussianNoiseSource;

}  // namespace blockwork
