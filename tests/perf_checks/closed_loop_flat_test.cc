// The flat baseline of the closed-loop benchmarks (tests/support/closed_loop_flat.h)
// computes the same derivatives as the diagram (diagrams/paper_closed_loop.h),
// to 1e-12 relative, at states on the nominal trajectory and at random
// perturbations of them (contact on and off, MRAC adapting and frozen).
#include "support/closed_loop_flat.h"
#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

#include <random>

namespace blockwork::test {
namespace {

diagrams::ClosedLoop NominalLoop() {
  diagrams::ClosedLoopOptions o = diagrams::ClosedLoopOptions::Defaults();
  o.log = false;
  return diagrams::BuildClosedLoop(o);
}

// Largest |a_i - b_i| / max(|b_i|, 1e-6 * ||b||_inf): relative per entry,
// with a floor so that an entry that is zero up to rounding (e.g. a frozen
// MRAC derivative next to one of 1e6) does not divide by ~0.
double MaxRelativeDifference(const Vector& a, const Vector& b) {
  const double floor = 1e-6 * b.cwiseAbs().maxCoeff();
  double worst = 0.0;
  for (int i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max({std::abs(b[i]), floor, 1e-300}));
  return worst;
}

TEST(ClosedLoopFlat, MatchesTheDiagramDerivatives) {
  const diagrams::ClosedLoop loop = NominalLoop();
  const Diagram& d = *loop.diagram;
  ASSERT_EQ(d.num_continuous_states(), 25);
  const FlatClosedLoop flat(loop);

  // States on the trajectory (after the initialization events, then at a
  // few times of the nominal run).
  std::vector<std::pair<double, Vector>> points;
  Simulator sim(d, loop.options.simulator);
  sim.Initialize();
  points.push_back({0.0, sim.get_context().continuous_state()});
  for (double t : {0.01, 0.2, 0.6}) {
    sim.AdvanceTo(t);
    points.push_back({t, sim.get_context().continuous_state()});
  }

  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto ctx = d.CreateDefaultContext();
  Vector a(25), b(25);
  int contact = 0, adapting = 0, count = 0;
  for (const auto& [t0, x0] : points) {
    for (int k = 0; k < 25; ++k) {
      Vector x = x0;
      double t = t0;
      if (k > 0) {  // perturb every state by 1 % of its size (or 1e-3) and the time
        for (int i = 0; i < 25; ++i) x[i] += n01(rng) * std::max(0.01 * std::abs(x0[i]), 1e-3);
        t = std::max(0.0, t0 + 0.05 * n01(rng));
      }
      ctx->SetTime(t);
      ctx->get_mutable_continuous_state() = x;
      d.CalcTimeDerivatives(*ctx, a);
      flat.Derivatives(t, x.data(), b.data());
      std::string differing;
      for (int i = 0; i < 25; ++i)
        if (a[i] != b[i]) differing += " " + std::to_string(i);
      EXPECT_LE(MaxRelativeDifference(a, b), 1e-12)
          << "t = " << t << ", point " << count << ", entries that differ:" << differing << "\ndiagram "
          << a.transpose() << "\nflat    " << b.transpose();
      contact += x[1] != 0.0 && loop.options.contact.y_s >
                     robot::ForwardKinematics(loop.options.arm.geometry, robot::Vec2(x[0], x[1]))(1);
      adapting += b.segment(21, 4).cwiseAbs().maxCoeff() > 0.0;  // MRAC is the last leaf with state
      ++count;
    }
  }
  // The sample covers both sides of the contact and of the MRAC's freeze.
  EXPECT_GT(contact, 0);
  EXPECT_LT(contact, count);
  EXPECT_GT(adapting, 0);
  EXPECT_LT(adapting, count);
}

}  // namespace
}  // namespace blockwork::test
