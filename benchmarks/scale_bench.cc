// Scale (docs/performance.md, part 4).
//
//   Build/<v>/N: time to make a diagram of N Gain blocks (k = 1) in a chain
//     and its default context, and the heap it holds (bytes_per_block).
//     v = baseline (only constructing the N blocks: the unavoidable part),
//         diagram (one flat diagram), nested3 (three levels: the root holds
//         N/100 diagrams of 10 diagrams of 10 blocks each).
//   StiffChain/<solver>/N: N first-order lags in a chain, time constants
//     log-spaced from 1e-4 s to 1 s (stiffness ratio 1e4), driven by a
//     constant 1, simulated over 1 s with CVODE BDF (rtol 1e-6, atol 1e-8);
//     solver = dense (baseline), banded (bandwidth found from the sparsity
//     pattern), klu (sparse). Reports steps, RHS and Jacobian evaluations
//     (cost per step = CPU time / steps); the states are checked to stay
//     in [0, 1].
#include "bench_util.h"
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <malloc.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace blockwork::bench {
namespace {

long HeapInUse() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<long>(mi.uordblks + mi.hblkhd);
}

std::unique_ptr<System> MakeBlock(int i) { return std::make_unique<Gain>(1.0, 1, "g" + std::to_string(i)); }

// A chain of the given systems, exporting the first input and the last output.
std::unique_ptr<Diagram> Chain(const std::string& name, std::vector<std::unique_ptr<System>> parts) {
  DiagramBuilder b(name);
  std::vector<System*> p;
  p.reserve(parts.size());
  for (auto& s : parts) p.push_back(b.AddSystem(std::move(s)));
  for (size_t i = 1; i < p.size(); ++i) b.Connect(p[i - 1]->get_output_port(), p[i]->get_input_port());
  b.ExportInput(p.front()->get_input_port(), "u");
  b.ExportOutput(p.back()->get_output_port(), "y");
  return b.Build();
}

std::unique_ptr<Diagram> BuildFlat(int n) {
  std::vector<std::unique_ptr<System>> parts;
  parts.reserve(n);
  for (int i = 0; i < n; ++i) parts.push_back(MakeBlock(i));
  return Chain("flat", std::move(parts));
}

std::unique_ptr<Diagram> BuildNested(int n) {
  int k = 0;
  std::vector<std::unique_ptr<System>> mids;
  for (int m = 0; m < n / 100; ++m) {
    std::vector<std::unique_ptr<System>> inners;
    for (int j = 0; j < 10; ++j) {
      std::vector<std::unique_ptr<System>> leaves;
      for (int l = 0; l < 10; ++l) leaves.push_back(MakeBlock(k++));
      inners.push_back(Chain("inner" + std::to_string(j), std::move(leaves)));
    }
    mids.push_back(Chain("mid" + std::to_string(m), std::move(inners)));
  }
  return Chain("nested", std::move(mids));
}

template <class Make>
void RunBuild(benchmark::State& state, Make make) {
  const int n = static_cast<int>(state.range(0));
  long bytes = 0;
  for (auto _ : state) {
    const long before = HeapInUse();
    auto made = make(n);
    bytes = HeapInUse() - before;
    benchmark::DoNotOptimize(made.get());
    state.PauseTiming();  // freeing is not part of building
    made.reset();
    state.ResumeTiming();
  }
  state.counters["units"] = n;
  state.counters["bytes_per_block"] = static_cast<double>(bytes) / n;
}

struct Built {
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Context> context;
};

void BM_BuildBaseline(benchmark::State& state) {
  RunBuild(state, [](int n) {
    auto v = std::make_unique<std::vector<std::unique_ptr<System>>>();
    v->reserve(n);
    for (int i = 0; i < n; ++i) v->push_back(MakeBlock(i));
    return v;
  });
}
void BM_BuildFlat(benchmark::State& state) {
  RunBuild(state, [](int n) {
    auto b = std::make_unique<Built>();
    b->diagram = BuildFlat(n);
    b->context = b->diagram->CreateDefaultContext();
    return b;
  });
}
void BM_BuildNested(benchmark::State& state) {
  RunBuild(state, [](int n) {
    auto b = std::make_unique<Built>();
    b->diagram = BuildNested(n);
    b->context = b->diagram->CreateDefaultContext();
    return b;
  });
}

void BuildSizes(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond);
  for (int n : {1000, 10000, 100000}) b->Arg(n);
  b->Iterations(3);
}
BENCHMARK(BM_BuildBaseline)->Name("Build/baseline")->Apply(BuildSizes);
BENCHMARK(BM_BuildFlat)->Name("Build/diagram")->Apply(BuildSizes);
BENCHMARK(BM_BuildNested)->Name("Build/nested3")->Apply(BuildSizes);

// ---- stiff chain --------------------------------------------------------------

double ChainTau(int i, int n) { return std::pow(10.0, -4.0 + 4.0 * i / std::max(n - 1, 1)); }

std::unique_ptr<Diagram> BuildStiffChain(int n) {
  DiagramBuilder b("stiff_chain");
  auto* src = b.AddSystem<Constant>(1.0, "one");
  const OutputPort* prev = &src->get_output_port();
  for (int i = 0; i < n; ++i) {
    auto* lag = b.AddSystem<FirstOrderLag>(ChainTau(i, n), 1, "lag" + std::to_string(i));
    b.Connect(*prev, lag->get_input_port());
    prev = &lag->get_output_port();
  }
  return b.Build();
}

void RunStiffChain(benchmark::State& state, LinearSolverKind solver) {
  const int n = static_cast<int>(state.range(0));
  auto diagram = BuildStiffChain(n);
  SimulatorConfig config;
  config.integrator = IntegratorKind::kCvodeBdf;
  config.rtol = 1e-6;
  config.atol = 1e-8;
  config.linear_solver = solver;
  SimulatorStats stats;
  double worst = 0.0;
  for (auto _ : state) {
    Simulator sim(*diagram, config);
    sim.AdvanceTo(1.0);
    stats = sim.stats();
    // A chain of lags driven by a step from rest never overshoots: every
    // state stays in [0, 1] (a cheap check that the solver did not go astray).
    const auto x = sim.get_context().continuous_state();
    worst = x.cwiseAbs().maxCoeff();
    benchmark::DoNotOptimize(worst);
  }
  if (!(worst <= 1.0 + 1e-4)) state.SkipWithError("a lag overshot its input");
  state.counters["units"] = n;
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(stats.jacobian_evals);
}

void BM_StiffDense(benchmark::State& state) { RunStiffChain(state, LinearSolverKind::kDense); }
void BM_StiffBanded(benchmark::State& state) { RunStiffChain(state, LinearSolverKind::kBanded); }
void BM_StiffKlu(benchmark::State& state) { RunStiffChain(state, LinearSolverKind::kKlu); }

// The dense solve costs O(N^3) per Jacobian (4.5 s of CPU at N = 1000), so
// its default run stops at 300; --benchmark_filter=StiffChain/dense with
// the sizes below edited shows the rest.
void DenseSizes(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(1);
  for (int n : {10, 30, 100, 300}) b->Arg(n);
}
void SparseSizes(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(1);
  for (int n : {10, 30, 100, 300, 1000, 3000}) b->Arg(n);
}
BENCHMARK(BM_StiffDense)->Name("StiffChain/dense")->Apply(DenseSizes);
BENCHMARK(BM_StiffBanded)->Name("StiffChain/banded")->Apply(SparseSizes);
BENCHMARK(BM_StiffKlu)->Name("StiffChain/klu")->Apply(SparseSizes);

}  // namespace
}  // namespace blockwork::bench

BLOCKWORK_BENCHMARK_MAIN()
