// A sampled-data loop: a continuous plant under a discrete state feedback
// through a zero-order hold, built from library blocks and checked against
// the exact discretization with every integrator (docs/examples.md; ctest
// example_sampled_data). Prints, per integrator, the largest error over the
// samples and what the integration cost; exits non-zero if an error is
// above the bound.
#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <unsupported/Eigen/MatrixFunctions>  // Matrix::exp(), Debian's libeigen3-dev

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

using namespace blockwork;

namespace {

// Plant x' = A x + B u: a lightly damped oscillator (w = 2 rad/s, damping
// ratio 0.1) driven by a force. Controller u[k] = -K x(t_k), held constant
// over [t_k, t_k + T) by a zero-order hold.
const Matrix A = (Matrix(2, 2) << 0, 1, -4, -0.4).finished();
const Matrix B = (Matrix(2, 1) << 0, 1).finished();
const Matrix K = (Matrix(1, 2) << 3, 1.5).finished();
const Vector x0 = (Vector(2) << 1, 0).finished();
const double T = 0.05;  // sample period [s]
const int N = 200;      // samples compared: t_k = k T, k = 0..N (10 s)

//   x --+--> [A] -----------------------+
//       |                               v
//       +--> [zoh] --> [-K] --> [B] --> (sum) --> [integrator] --> x
//       |
//       +--> [logger]   (records x at every t_k)
std::unique_ptr<Diagram> BuildLoop(const SignalLogger** logger) {
  DiagramBuilder builder("sampled_loop");
  auto* x = builder.AddSystem<Integrator>(x0, "x");
  auto* a = builder.AddSystem<Gain>(A, "A");
  auto* b = builder.AddSystem<Gain>(B, "B");
  auto* sum = builder.AddSystem<Adder>("++", 2, "sum");
  auto* zoh = builder.AddSystem<ZeroOrderHold>(2, T, 0.0, "zoh");
  auto* k = builder.AddSystem<Gain>(Matrix(-K), "K");
  *logger = builder.AddSystem<SignalLogger>(2, T, 0.0, "logger");
  builder.Connect(x->get_output_port("y"), a->get_input_port("u"));
  builder.Connect(a->get_output_port("y"), sum->get_input_port("u0"));
  builder.Connect(b->get_output_port("y"), sum->get_input_port("u1"));
  builder.Connect(sum->get_output_port("y"), x->get_input_port("u"));
  builder.Connect(x->get_output_port("y"), zoh->get_input_port("u"));
  builder.Connect(zoh->get_output_port("y"), k->get_input_port("u"));
  builder.Connect(k->get_output_port("y"), b->get_input_port("u"));
  builder.Connect(x->get_output_port("y"), (*logger)->get_input_port("u"));
  return builder.Build();
}

}  // namespace

int main() try {
  // Exact discretization: over one period u is constant, so
  //   x[k+1] = Phi x[k] + Gamma u[k],  Phi = e^(A T),  Gamma = (int_0^T e^(A s) ds) B,
  // both read off one matrix exponential: e^([A B; 0 0] T) = [Phi Gamma; 0 I].
  Matrix M = Matrix::Zero(3, 3);
  M.topLeftCorner(2, 2) = A;
  M.topRightCorner(2, 1) = B;
  const Matrix E = (M * T).exp();
  const Matrix Phi = E.topLeftCorner(2, 2), Gamma = E.topRightCorner(2, 1);
  Matrix exact(2, N + 1);
  exact.col(0) = x0;
  for (int k = 0; k < N; ++k) exact.col(k + 1) = Phi * exact.col(k) - Gamma * (K * exact.col(k));

  const SignalLogger* logger = nullptr;
  const auto diagram = BuildLoop(&logger);

  // Two settings: the default tolerances, where the integrators' costs are
  // compared (docs/examples.md), and tight ones, which check the sampling
  // itself. The bounds are about 4 and 25 times the largest error measured
  // (BDF's, 2.4e-5 and 4e-9). A sample taken late by d moves x by about
  // 0.5 d (measured), so the tight check would see every sample shifted by
  // 0.2 us (4e-6 T); a missed sample changes x by 3e-2 (the first one) to
  // 2e-6 (the last one, x having decayed).
  struct Setting {
    double rtol, atol, bound;
  };
  bool ok = true;
  std::printf("sampled-data loop, T = %g s, %d samples (%g s), max error over the samples of |x - x_exact|_inf\n", T, N,
              N * T);
  for (const Setting& setting : {Setting{1e-6, 1e-8, 1e-4}, Setting{1e-10, 1e-12, 1e-7}}) {
    std::printf("\nrtol %g, atol %g (bound %g)\n", setting.rtol, setting.atol, setting.bound);
    std::printf("%-14s %10s %7s %8s %10s %9s %8s\n", "integrator", "max error", "steps", "rhs", "jacobians",
                "restarts", "ms");
    for (const char* name : {"bdf", "adams", "erk", "esdirk"}) {
      SimulatorConfig config;
      config.integrator = IntegratorKindFromString(name);
      config.rtol = setting.rtol;
      config.atol = setting.atol;
      Simulator sim(*diagram, config);
      const auto start = std::chrono::steady_clock::now();
      sim.AdvanceTo(N * T);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

      // The logger holds x at every t_k, k = 0..N (a missing sample fails).
      const SignalLog& log = logger->GetLog(sim.get_context());
      double err = log.num_samples() == N + 1 ? 0.0 : HUGE_VAL;
      for (int k = 0; k < log.num_samples() && k <= N; ++k)
        err = std::max(err, (log.value(k) - exact.col(k)).lpNorm<Eigen::Infinity>());
      ok = ok && err < setting.bound;
      const SimulatorStats& s = sim.stats();
      std::printf("%-14s %10.2e %7ld %8ld %10ld %9ld %8.2f%s\n", to_string(config.integrator).c_str(), err, s.steps,
                  s.rhs_evals, s.jacobian_evals, s.reinitializations, ms, err < setting.bound ? "" : "  ABOVE BOUND");
    }
  }
  std::printf("\n%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
} catch (const std::exception& ex) {
  std::fprintf(stderr, "sampled_data: %s\n", ex.what());
  return 2;
}
