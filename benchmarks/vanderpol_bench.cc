// Van der Pol (docs/performance.md, part 5).
//
//   VanDerPol/flat/mu:    the ODE as one LeafSystem (baseline)
//   VanDerPol/diagram/mu: the same ODE from 8 primitive blocks
// mu = 1 over 20 s and mu = 1000 over 3000 s, CVODE BDF, rtol = atol = 1e-6.
// Counters: steps, RHS and Jacobian evaluations, the final state and its
// distance from the reference (err_x1, err_x2).
#include "bench_util.h"
#include "support/vanderpol.h"
#include <blockwork/framework/simulator.h>

#include <cmath>

namespace blockwork::bench {
namespace {
using test::BuildVanDerPolDiagram;
using test::kVanDerPolMu1;
using test::kVanDerPolMu1000;
using test::VanDerPolLeaf;
using test::VanDerPolReference;

const VanDerPolReference& Reference(int mu) { return mu == 1 ? kVanDerPolMu1 : kVanDerPolMu1000; }

void Run(benchmark::State& state, const System& system) {
  const VanDerPolReference& ref = Reference(static_cast<int>(state.range(0)));
  SimulatorConfig config;
  config.integrator = IntegratorKind::kCvodeBdf;
  config.rtol = 1e-6;
  config.atol = 1e-6;
  config.max_steps = 1000000;
  SimulatorStats stats;
  Vector x(2);
  for (auto _ : state) {
    Simulator sim(system, config);
    sim.AdvanceTo(ref.t_final);
    stats = sim.stats();
    x = sim.get_context().continuous_state();
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(stats.jacobian_evals);
  state.counters["x1"] = x[0];
  state.counters["x2"] = x[1];
  state.counters["err_x1"] = std::abs(x[0] - ref.x1);
  state.counters["err_x2"] = std::abs(x[1] - ref.x2);
}

void BM_Flat(benchmark::State& state) {
  VanDerPolLeaf leaf(Reference(static_cast<int>(state.range(0))).mu);
  Run(state, leaf);
}
void BM_Diagram(benchmark::State& state) {
  auto diagram = BuildVanDerPolDiagram(Reference(static_cast<int>(state.range(0))).mu);
  Run(state, *diagram);
}

BENCHMARK(BM_Flat)->Name("VanDerPol/flat")->Arg(1)->Arg(1000)->Unit(benchmark::kMicrosecond)->MinTime(0.3);
BENCHMARK(BM_Diagram)->Name("VanDerPol/diagram")->Arg(1)->Arg(1000)->Unit(benchmark::kMicrosecond)->MinTime(0.3);

}  // namespace
}  // namespace blockwork::bench

BLOCKWORK_BENCHMARK_MAIN()
