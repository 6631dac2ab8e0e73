// Framework overhead (docs/performance.md, part 1).
//
// A chain of N leaves in one diagram, against a hand-written loop doing the
// same copies / arithmetic in the same run:
//   Output/<v>/N:  N unit pass-through leaves, y_i = u_i, u_0 = the diagram
//                  input (changed every iteration), CalcOutput of the last.
//                  v = diagram (a minimal pass-through leaf), gain (the
//                  library's Gain block, k = 1, which reads its parameter).
//   Integrators/<v>/N: N integrators in a chain (dx_i/dt = x_{i-1}),
//                  CalcTimeDerivatives (every output y_i = x_i, then every
//                  derivative).
//   Lags/<v>/N:    N first-order lags in a chain (dx_i/dt = (x_{i-1} - x_i)/tau_i).
// The summary reports cpu(diagram) / cpu(flat) and the extra ns per leaf.
#include "bench_util.h"
#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/framework/diagram_builder.h>

#include <memory>
#include <string>
#include <vector>

namespace blockwork::bench {
namespace {

// The smallest useful leaf: y = u, one number.
class PassThrough final : public LeafSystem {
 public:
  explicit PassThrough(std::string name) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, Feedthrough::On({u_}), &PassThrough::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.input(u_); }
  InputPortIndex u_;
};

// A chain leaf_0 -> leaf_1 -> ... -> leaf_{N-1}; leaf_0's input is the
// diagram's input 0, leaf_{N-1}'s output its output 0.
template <class MakeLeaf>
std::unique_ptr<Diagram> BuildChain(int n, MakeLeaf make) {
  DiagramBuilder b("chain");
  std::vector<System*> leaves;
  leaves.reserve(n);
  for (int i = 0; i < n; ++i) leaves.push_back(b.AddSystem(make(i, "b" + std::to_string(i))));
  for (int i = 1; i < n; ++i) b.Connect(leaves[i - 1]->get_output_port(), leaves[i]->get_input_port());
  b.ExportInput(leaves.front()->get_input_port(), "u");
  b.ExportOutput(leaves.back()->get_output_port(), "y");
  return b.Build();
}

template <class MakeLeaf>
void RunOutputDiagram(benchmark::State& state, MakeLeaf make) {
  const int n = static_cast<int>(state.range(0));
  auto diagram = BuildChain(n, make);
  auto ctx = diagram->CreateDefaultContext();
  Vector u(1), y(1);
  double v = 0.0;
  for (auto _ : state) {
    u[0] = (v += 1.0);
    ctx->FixInputPortValue(InputPortIndex(0), u);
    diagram->CalcOutput(*ctx, OutputPortIndex(0), y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  if (y[0] != v) state.SkipWithError("wrong output");
  state.counters["units"] = n;
}

void BM_OutputDiagram(benchmark::State& state) {
  RunOutputDiagram(state, [](int, std::string name) { return std::make_unique<PassThrough>(std::move(name)); });
}
void BM_OutputGain(benchmark::State& state) {
  RunOutputDiagram(state, [](int, std::string name) { return std::make_unique<Gain>(1.0, 1, std::move(name)); });
}

// The same copies by hand: one buffer per leaf output.
void BM_OutputFlat(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<double> buffers(n);
  double input = 0.0, y = 0.0, v = 0.0;
  for (auto _ : state) {
    input = (v += 1.0);
    benchmark::DoNotOptimize(input);
    buffers[0] = input;
    for (int i = 1; i < n; ++i) buffers[i] = buffers[i - 1];
    y = buffers[n - 1];
    benchmark::DoNotOptimize(y);
    benchmark::ClobberMemory();
  }
  if (y != v) state.SkipWithError("wrong output");
  state.counters["units"] = n;
}

template <class MakeLeaf>
void RunDerivativesDiagram(benchmark::State& state, MakeLeaf make) {
  const int n = static_cast<int>(state.range(0));
  auto diagram = BuildChain(n, make);
  auto ctx = diagram->CreateDefaultContext();
  for (int i = 0; i < n; ++i) ctx->get_mutable_continuous_state()[i] = 1.0 + i;
  Vector u(1), xdot(n);
  double v = 0.0;
  for (auto _ : state) {
    u[0] = (v += 1.0);
    ctx->FixInputPortValue(InputPortIndex(0), u);
    diagram->CalcTimeDerivatives(*ctx, xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
  state.counters["units"] = n;
}

void BM_IntegratorsDiagram(benchmark::State& state) {
  RunDerivativesDiagram(state, [](int, std::string name) { return std::make_unique<Integrator>(1, std::move(name)); });
}

double Tau(int i) { return 1.0 + 0.001 * i; }

void BM_LagsDiagram(benchmark::State& state) {
  RunDerivativesDiagram(state,
                        [](int i, std::string name) { return std::make_unique<FirstOrderLag>(Tau(i), 1, std::move(name)); });
}

// Hand-written: outputs y_i = x_i, then dx_i/dt = y_{i-1} (integrators) or
// (y_{i-1} - x_i) / tau_i (lags), with y_{-1} = the input.
template <bool kLag>
void RunDerivativesFlat(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<double> x(n), y(n), xdot(n), tau(n);
  for (int i = 0; i < n; ++i) {
    x[i] = 1.0 + i;
    tau[i] = Tau(i);
  }
  double input = 0.0, v = 0.0;
  for (auto _ : state) {
    input = (v += 1.0);
    benchmark::DoNotOptimize(input);
    for (int i = 0; i < n; ++i) y[i] = x[i];
    for (int i = 0; i < n; ++i) {
      const double u = i == 0 ? input : y[i - 1];
      xdot[i] = kLag ? (u - x[i]) / tau[i] : u;
    }
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
  state.counters["units"] = n;
}
void BM_IntegratorsFlat(benchmark::State& state) { RunDerivativesFlat<false>(state); }
void BM_LagsFlat(benchmark::State& state) { RunDerivativesFlat<true>(state); }

void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {3, 10, 100, 1000, 10000}) b->Arg(n);
  b->MinTime(0.2);
}

BENCHMARK(BM_OutputFlat)->Name("Output/flat")->Apply(Sizes);
BENCHMARK(BM_OutputDiagram)->Name("Output/diagram")->Apply(Sizes);
BENCHMARK(BM_OutputGain)->Name("Output/gain")->Apply(Sizes);
BENCHMARK(BM_IntegratorsFlat)->Name("Integrators/flat")->Apply(Sizes);
BENCHMARK(BM_IntegratorsDiagram)->Name("Integrators/diagram")->Apply(Sizes);
BENCHMARK(BM_LagsFlat)->Name("Lags/flat")->Apply(Sizes);
BENCHMARK(BM_LagsDiagram)->Name("Lags/diagram")->Apply(Sizes);

}  // namespace
}  // namespace blockwork::bench

BLOCKWORK_BENCHMARK_MAIN()
