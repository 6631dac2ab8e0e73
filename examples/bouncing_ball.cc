// A bouncing ball: a witness function (zero crossing) and a state reset,
// checked against the closed form (docs/examples.md; ctest
// example_bouncing_ball). Runs every integrator and prints the error of each
// impact time; exits non-zero if one is off, or if an impact is missing or
// extra.
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/simulator.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

using namespace blockwork;

// A ball in free fall above a floor at h = 0: state [h, v], h' = v, v' = -g.
// When h falls through 0 the witness "ground" fires and its handler
// reflects the velocity with restitution e: v <- -e v. The impact times are
// recorded in the context's abstract state, not in the block, so the block
// stays immutable and every context (every run) has its own record.
class Ball : public LeafSystem {
 public:
  Ball(double h0, double g, double e) : LeafSystem("ball"), g_(g), e_(e) {
    DeclareContinuousState((Vector(2) << h0, 0.0).finished(), {"h", "v"});
    impacts_ = DeclareAbstractState(std::vector<double>{});
    // kFalling: only a downward crossing is an impact; the ball leaving the
    // floor after the reset (h about 0, v > 0) is not one.
    DeclareWitnessFunction(
        "ground", CrossingDirection::kFalling, Feedthrough::None(),  // reads state only
        [](const Context& c) { return c.continuous_state()(0); },
        [this](Context& c) {
          c.get_mutable_abstract_state<std::vector<double>>(impacts_).push_back(c.time());
          c.get_mutable_continuous_state()(1) *= -e_;
          return EventStatus::Succeeded();
        });
  }
  const std::vector<double>& impacts(const Context& c) const {
    return c.get_abstract_state<std::vector<double>>(impacts_);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot << c.continuous_state()(1), -g_;
  }
  double g_, e_;
  AbstractStateIndex impacts_;
};

int main() try {
  const double h0 = 1.0, g = 9.81, e = 0.8;
  const int n = 10;  // impacts simulated

  // Closed form. The first fall from rest takes t_1 = sqrt(2 h0 / g) and
  // ends at speed v_1 = g t_1. After impact k the ball leaves at e^k v_1
  // and is back on the floor 2 e^k v_1 / g = 2 e^k t_1 later:
  //   t_{k+1} = t_k + 2 e^k t_1,  i.e.  t_k = t_1 (1 + 2 e (1 - e^(k-1)) / (1 - e)).
  // The impacts accumulate at t* = t_1 (1 + e) / (1 - e) = 4.064 s, which no
  // integrator can reach (docs/simulator.md, "Zeno guard"); 10 impacts end
  // at 3.58 s, the last flight still 0.12 s long.
  const double t1 = std::sqrt(2 * h0 / g);
  std::vector<double> exact{t1};
  for (int k = 1; k <= n; ++k) exact.push_back(exact.back() + 2 * std::pow(e, k) * t1);  // n + 1 times

  // Between impacts h is a parabola, so what errs is the integrators' error
  // control and the root location. At rtol 1e-10, atol 1e-12 the worst
  // relative error is 6e-11 (BDF; the others 6e-14, docs/examples.md). The
  // bound is 100 times that, and 6 orders below what a crossing located to
  // a step (1e-3 s) or a lost bounce (0.1 s) would give.
  const double bound = 1e-8;
  const char* names[] = {"bdf", "adams", "erk", "esdirk"};
  std::vector<std::vector<double>> impacts;
  std::vector<SimulatorStats> stats;
  for (const char* name : names) {
    SimulatorConfig config;
    config.integrator = IntegratorKindFromString(name);
    config.rtol = 1e-10;
    config.atol = 1e-12;
    Ball ball(h0, g, e);
    Simulator sim(ball, config);
    sim.AdvanceTo(0.5 * (exact[n - 1] + exact[n]));  // halfway between impacts n and n + 1
    impacts.push_back(ball.impacts(sim.get_context()));
    stats.push_back(sim.stats());
  }

  std::printf("bouncing ball: h0 = %g m, e = %g, g = %g m/s^2; rtol 1e-10, atol 1e-12\n", h0, e, g);
  std::printf("relative error of each impact time against the closed form (bound %g)\n\n", bound);
  std::printf("%6s %16s", "impact", "closed form [s]");
  for (const char* name : names) std::printf(" %9s", name);
  std::printf("\n");
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    std::printf("%6d %16.12f", k + 1, exact[k]);
    for (const std::vector<double>& t : impacts) {
      const double err = k < static_cast<int>(t.size()) ? std::abs(t[k] - exact[k]) / exact[k] : HUGE_VAL;
      ok = ok && err < bound;
      std::printf(" %9.1e", err);
    }
    std::printf("\n");
  }
  std::printf("%-23s", "impacts");
  for (const std::vector<double>& t : impacts) {
    ok = ok && static_cast<int>(t.size()) == n;
    std::printf(" %9zu", t.size());
  }
  const auto row = [&](const char* label, long SimulatorStats::*counter) {
    std::printf("\n%-23s", label);
    for (const SimulatorStats& s : stats) std::printf(" %9ld", s.*counter);
  };
  row("steps", &SimulatorStats::steps);
  row("rhs evaluations", &SimulatorStats::rhs_evals);
  row("restarts", &SimulatorStats::reinitializations);
  std::printf("\n\n%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
} catch (const std::exception& ex) {
  std::fprintf(stderr, "bouncing_ball: %s\n", ex.what());
  return 2;
}
