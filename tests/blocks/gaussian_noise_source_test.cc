#include <blockwork/blocks/gaussian_noise_source.h>

#include <blockwork/blocks/signal_logger.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/evaluate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

// Samples k = 0..n-1 through the block's own discrete update, in a fresh context.
Matrix SampleByUpdate(const GaussianNoiseSource& noise, int n) {
  auto ctx = noise.CreateDefaultContext();
  Matrix out(noise.size(), n);
  for (int k = 0; k < n; ++k) {
    ctx->SetTime(noise.offset() + k * noise.period());
    ctx->get_mutable_discrete_state() = test::DiscreteUpdate(noise, *ctx);
    out.col(k) = noise.get_output_port().Eval(*ctx);
  }
  return out;
}

TEST(GaussianNoiseSource, DeclaresAPeriodicSourceWithoutInputsStartingAtZero) {
  GaussianNoiseSource noise(Vec({0.05, 2.0}), 1e-3, 42, "noise");
  EXPECT_EQ(noise.num_input_ports(), 0);
  EXPECT_TRUE(noise.get_output_port().feedthrough().empty());
  ASSERT_EQ(noise.periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(noise.periodic_discrete_updates()[0].period, 1e-3);
  auto ctx = noise.CreateDefaultContext();
  EXPECT_EQ(noise.get_output_port().Eval(*ctx), Vector::Zero(2));  // before the first sample
}

TEST(GaussianNoiseSource, SameSeedSameSequenceDifferentSeedDifferent) {
  GaussianNoiseSource a(1.0, 3, 0.01, 7, "a");
  GaussianNoiseSource b(1.0, 3, 0.01, 7, "b");
  GaussianNoiseSource c(1.0, 3, 0.01, 8, "c");
  const Matrix sa = SampleByUpdate(a, 200);
  EXPECT_EQ(sa, SampleByUpdate(a, 200));  // another context of the same block
  EXPECT_EQ(sa, SampleByUpdate(b, 200));  // another block with the same seed
  const Matrix sc = SampleByUpdate(c, 200);
  int equal = 0;
  for (int k = 0; k < 200; ++k)
    for (int i = 0; i < 3; ++i) equal += sa(i, k) == sc(i, k);
  EXPECT_EQ(equal, 0);
  // Entries of one sample are different draws, not copies.
  EXPECT_NE(sa(0, 0), sa(1, 0));
}

TEST(GaussianNoiseSource, SampleStatisticsMatchTheStd) {
  // 10000 i.i.d. N(0, s^2) samples per entry: the sample mean has std
  // s/100 and the sample std has std ~ s/sqrt(2*10000) = 0.0071 s; 5-sigma
  // bounds make a false failure essentially impossible for a good generator,
  // while a wrong scale, a bias or a correlated stream fails.
  const int n = 10000;
  const Vector s = Vec({0.05, 1.0, 3.0});
  GaussianNoiseSource noise(s, 1e-3, 12345, "noise");
  const Matrix x = SampleByUpdate(noise, n);
  for (int i = 0; i < 3; ++i) {
    const double mean = x.row(i).mean();
    const double var = (x.row(i).array() - mean).square().sum() / (n - 1);
    EXPECT_NEAR(mean, 0.0, 5.0 * s[i] / std::sqrt(n)) << "entry " << i;
    EXPECT_NEAR(std::sqrt(var), s[i], 5.0 * s[i] / std::sqrt(2.0 * n)) << "entry " << i;
    // Lag-1 autocorrelation of independent samples: ~N(0, 1/n).
    double r = 0.0;
    for (int k = 1; k < n; ++k) r += (x(i, k) - mean) * (x(i, k - 1) - mean);
    r /= (n - 1) * var;
    EXPECT_NEAR(r, 0.0, 5.0 / std::sqrt(n)) << "entry " << i;
  }
  // Cross-correlation between entries ~N(0, 1/n) too.
  const Eigen::RowVectorXd z0 = x.row(0) / s[0], z1 = x.row(1) / s[1];
  EXPECT_NEAR(z0.dot(z1) / n, 0.0, 5.0 / std::sqrt(n));
  // Tails: P(|z| > 3) = 0.0027, so ~27 of 10000 (Poisson, std ~5.2).
  int beyond3 = 0;
  for (int k = 0; k < n; ++k) beyond3 += std::abs(z0[k]) > 3.0;
  EXPECT_GT(beyond3, 5);
  EXPECT_LT(beyond3, 55);
}

TEST(GaussianNoiseSource, PowerSpectralDensityForm) {
  auto noise = GaussianNoiseSource::FromPowerSpectralDensity(Vec({2e-3}), 1e-3, 1, "bl");
  // std = sqrt(psd / period) = sqrt(2).
  auto ctx = noise->CreateDefaultContext();
  EXPECT_DOUBLE_EQ(ctx->numeric_parameter(noise->std_parameter())[0], std::sqrt(2.0));
  EXPECT_EQ(noise->period(), 1e-3);
  EXPECT_EQ(noise->seed(), 1u);
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource::FromPowerSpectralDensity(Vec({-1.0}), 1e-3, 1, "bl"); }),
              HasSubstr("GaussianNoiseSource 'bl': parameter 'psd' is [-1]; expected every entry finite and >= 0"));
}

TEST(GaussianNoiseSource, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource(Vec({1.0, -0.1}), 0.01, 1, "noise"); }),
              HasSubstr("GaussianNoiseSource 'noise': parameter 'std' is [1, -0.1]; expected every entry finite "
                        "and >= 0 (entry 1 is not)"));
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource(-1.0, 2, 0.01, 1, "noise"); }),
              HasSubstr("GaussianNoiseSource 'noise': parameter 'std' is -1; expected a finite value >= 0"));
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource(1.0, 2, 0.0, 1, "noise"); }),
              HasSubstr("GaussianNoiseSource 'noise': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource(1.0, 0, 0.01, 1, "noise"); }),
              HasSubstr("GaussianNoiseSource 'noise': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { GaussianNoiseSource(1.0, 1, 0.01, 1, "noise", -0.5); }),
              HasSubstr("GaussianNoiseSource 'noise': parameter 'offset' is -0.5; expected a finite value >= 0"));
}

// Noise sampled at 1 kHz, logged at the midpoints between samples.
std::unique_ptr<Diagram> NoiseDiagram(std::uint64_t seed) {
  DiagramBuilder b("d");
  auto* noise = b.AddSystem<GaussianNoiseSource>(Vec({0.05, 1.0}), 1e-3, seed, "noise");
  auto* log = b.AddSystem<SignalLogger>(2, 1e-3, 0.5e-3, "log");
  b.Connect(noise->get_output_port(), log->get_input_port());
  return b.Build();
}

const SignalLog& RunAndGetLog(const Diagram& d, Simulator& sim, double t_final) {
  sim.AdvanceTo(t_final);
  const auto& log = static_cast<const SignalLogger&>(d.GetSubsystemByName("log"));
  return log.GetLog(sim.get_context());
}

TEST(GaussianNoiseSource, SimulatedRunsAreReproducibleAndHoldEachSample) {
  auto d = NoiseDiagram(42);
  Simulator sim1(*d), sim2(*d);
  const SignalLog& log1 = RunAndGetLog(*d, sim1, 1.0);
  const SignalLog& log2 = RunAndGetLog(*d, sim2, 1.0);
  ASSERT_EQ(log1.num_samples(), 1000);  // midpoints 0.0005 ... 0.9995
  EXPECT_EQ(log1.times(), log2.times());
  EXPECT_EQ(Matrix(log1.values()), Matrix(log2.values()));
  // Between samples k and k+1 the output is sample k: std * z(seed, k, i).
  for (int k = 0; k < log1.num_samples(); ++k) {
    EXPECT_EQ(log1.value(k)[0], 0.05 * GaussianNoiseSource::StandardNormal(42, k, 0)) << "k = " << k;
    EXPECT_EQ(log1.value(k)[1], 1.0 * GaussianNoiseSource::StandardNormal(42, k, 1)) << "k = " << k;
  }
  auto other = NoiseDiagram(43);
  Simulator sim3(*other);
  const SignalLog& log3 = RunAndGetLog(*other, sim3, 1.0);
  ASSERT_EQ(log3.num_samples(), 1000);
  EXPECT_NE(log3.value(0)[1], log1.value(0)[1]);
  EXPECT_NE(Matrix(log3.values()), Matrix(log1.values()));
}

}  // namespace
}  // namespace blockwork
