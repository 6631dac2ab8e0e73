// Diagram files (io/diagram_file.h, docs/performance.md "Diagram files"):
// what loading a diagram from its file costs against what it is for.
//
//   PaperFile/load: the paper's closed loop from its file,
//     diagrams/paper/nominal.yaml when the repository ships it, else the file
//     written from the C++ build (DescribeDiagram + FormatDiagramFile of the
//     loop of ClosedLoopOptions::Defaults() without its trace logger):
//     LoadDiagramFile + BuildDiagram, against simulating what the file
//     describes (the diagram it builds, with the loggers of its `log:`
//     section, its simulation settings, to its t_final: 10 s), the work a
//     run of the file does after loading it; paired (PaperPaired).
//     Requirement: ratio < 0.01.
//   PaperFileBare/load: the same load against the stricter baseline of the
//     C++ loop with no logger at all (Defaults(), log = false) simulated for
//     10 s.
//   Chain/<v>/N: N blocks in one diagram, a constant then gains and
//     integrators alternating, each feeding the next. v = baseline: built in
//     C++ with DiagramBuilder (AddSystem, Connect by port); file:
//     LoadDiagramFile + BuildDiagram of the same diagram written as a file
//     (generated here). Requirement: ratio <= 10 at N = 10,000.
//   Tree/<v>/N: the same N blocks as N/100 sub-diagrams of 100 blocks each
//     (each a chain exporting its first input and its last output), chained
//     in the root.
#include "bench_util.h"

#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>
#include <blockwork/io/diagram_file.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace blockwork::bench {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("blockwork_bench_" + name)).string();
}

// ---- the paper's loop ---------------------------------------------------------------------

diagrams::ClosedLoopOptions PaperOptions() {
  diagrams::ClosedLoopOptions o = diagrams::ClosedLoopOptions::Defaults();
  o.log = false;  // the trace logger adds publishes, not equations
  return o;
}

// The shipped file, or one written from the C++ build (with its simulator settings).
std::string PaperFilePath() {
  const std::string shipped = std::string(BLOCKWORK_SOURCE_DIR) + "/diagrams/paper/nominal.yaml";
  if (std::filesystem::exists(shipped)) return shipped;
  const diagrams::ClosedLoop loop = diagrams::BuildClosedLoop(PaperOptions());
  io::DiagramFile file;
  file.diagram = io::DescribeDiagram(*loop.diagram);
  file.simulation.config = loop.options.simulator;
  file.simulation.t_final = 10.0;
  const std::string path = TempPath("paper_nominal.yaml");
  io::SaveDiagramFile(file, path);
  return path;
}

// The path of the paper file, or "" (and the benchmark skipped) when there is none.
std::string PaperFileOrSkip(benchmark::State& state) {
  try {
    return PaperFilePath();
  } catch (const Error& e) {
    state.SkipWithError(("no paper file: " + std::string(e.what())).c_str());
    return "";
  }
}

// Process CPU time: the loader and the builder run on a thread of their own
// (io/deep_stack.h), whose time a thread clock would miss.
double CpuNs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

// Load and simulation measured in the same windows: one simulation and
// kLoads loads per iteration, in alternating order, so both see the same
// load on this shared VM (separate runs moved the ratio from 0.9 % to 1.1 %).
// The fastest tenth of each (the core to itself) gives the ratio;
// median_ratio is the median over the windows.
void PaperPaired(benchmark::State& state, bool simulate_the_file) {
  const std::string path = PaperFileOrSkip(state);
  if (path.empty()) return;
  const io::DiagramFile file = io::LoadDiagramFile(path);
  const io::BuiltDiagram built = io::BuildDiagram(file);
  const diagrams::ClosedLoop bare = diagrams::BuildClosedLoop(PaperOptions());
  const Diagram& simulated = simulate_the_file ? *built.diagram : *bare.diagram;
  const SimulatorConfig config = simulate_the_file ? file.simulation.config : bare.options.simulator;
  const double t_final = simulate_the_file ? file.simulation.t_final.value_or(10.0) : 10.0;
  constexpr int kLoads = 40;
  std::vector<double> load_ns, simulate_ns, ratio;
  long steps = 0;
  int leaves = 0;
  auto simulate = [&] {
    const double start = CpuNs();
    Simulator sim(simulated, config);
    sim.AdvanceTo(t_final);
    steps = sim.stats().steps;
    return CpuNs() - start;
  };
  auto load = [&] {
    const double start = CpuNs();
    for (int k = 0; k < kLoads; ++k) {
      const io::BuiltDiagram b = io::BuildDiagram(io::LoadDiagramFile(path));
      leaves = static_cast<int>(b.diagram->leaves().size());
    }
    return (CpuNs() - start) / kLoads;
  };
  bool simulate_first = true;
  for (auto _ : state) {
    double s, l;
    if (simulate_first) {
      s = simulate();
      l = load();
    } else {
      l = load();
      s = simulate();
    }
    simulate_first = !simulate_first;
    simulate_ns.push_back(s);
    load_ns.push_back(l);
    ratio.push_back(l / s);
  }
  const double l_fast = Quantile(load_ns, 0.1), s_fast = Quantile(simulate_ns, 0.1);
  state.counters["paired_ns"] = l_fast;
  state.counters["paired_base_ns"] = s_fast;
  state.counters["paired_ratio"] = l_fast / s_fast;
  state.counters["median_ratio"] = Quantile(ratio, 0.5);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["leaves"] = leaves;
  state.counters["loggers"] = simulate_the_file ? static_cast<double>(built.logged.size()) : 0.0;
}

void BM_PaperFile(benchmark::State& state) { PaperPaired(state, true); }
void BM_PaperFileBare(benchmark::State& state) { PaperPaired(state, false); }

BENCHMARK(BM_PaperFile)->Name("PaperFile/load")->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_PaperFileBare)->Name("PaperFileBare/load")->Unit(benchmark::kMillisecond)->Iterations(10);

// ---- 10,000 blocks ----------------------------------------------------------------------------

// Block k of a chain: "c" (k = 0), then gains "g<k>" (odd k) and integrators "i<k>" (even k).
std::string ChainName(int k) { return k == 0 ? "c" : (k % 2 ? "g" : "i") + std::to_string(k); }

std::unique_ptr<System> ChainBlock(int k) {
  if (k == 0) return std::make_unique<Constant>(1.0, "c");
  if (k % 2) return std::make_unique<Gain>(-0.5, 1, ChainName(k));
  return std::make_unique<Integrator>(Vector::Constant(1, 0.25), ChainName(k));
}

std::string ChainBlockText(int k, const std::string& indent) {
  if (k == 0) return indent + "- {name: c, type: constant, parameters: {value: 1}}\n";
  if (k % 2) return indent + "- {name: " + ChainName(k) + ", type: gain, parameters: {k: -0.5, size: 1}}\n";
  return indent + "- {name: " + ChainName(k) + ", type: integrator, parameters: {initial_value: 0.25}}\n";
}

std::unique_ptr<Diagram> ChainInCpp(int n) {
  DiagramBuilder b("chain");
  System* previous = nullptr;
  for (int k = 0; k < n; ++k) {
    System* s = b.AddSystem(ChainBlock(k));
    if (previous) b.Connect(previous->get_output_port(OutputPortIndex(0)), s->get_input_port(InputPortIndex(0)));
    previous = s;
  }
  return b.Build();
}

std::string ChainFile(int n) {
  std::string blocks = "blocks:\n", connections = "connections:\n";
  for (int k = 0; k < n; ++k) {
    blocks += ChainBlockText(k, "  ");
    if (k > 0) connections += "  - \"" + ChainName(k - 1) + ".y -> " + ChainName(k) + ".u\"\n";
  }
  return "blockwork: 1\nname: chain\n" + blocks + connections;
}

// N/100 sub-diagrams "d<j>" of 100 blocks; the first holds the constant.
constexpr int kPerSub = 100;

std::unique_ptr<Diagram> TreeInCpp(int n) {
  DiagramBuilder root("tree");
  const Diagram* previous = nullptr;
  for (int j = 0; j * kPerSub < n; ++j) {
    DiagramBuilder b("d" + std::to_string(j));
    System* first = nullptr;
    System* last = nullptr;
    for (int k = j * kPerSub; k < (j + 1) * kPerSub && k < n; ++k) {
      System* s = b.AddSystem(ChainBlock(k));
      if (last) b.Connect(last->get_output_port(OutputPortIndex(0)), s->get_input_port(InputPortIndex(0)));
      if (!first) first = s;
      last = s;
    }
    if (j > 0) b.ExportInput(first->get_input_port(InputPortIndex(0)), "u");
    b.ExportOutput(last->get_output_port(OutputPortIndex(0)), "y");
    const Diagram* d = root.AddSystem(b.Build());
    if (previous) root.Connect(previous->get_output_port(OutputPortIndex(0)), d->get_input_port(InputPortIndex(0)));
    previous = d;
  }
  return root.Build();
}

std::string TreeFile(int n) {
  std::string text = "blockwork: 1\nname: tree\nblocks:\n", connections = "connections:\n";
  for (int j = 0; j * kPerSub < n; ++j) {
    const std::string name = "d" + std::to_string(j);
    text += "  - name: " + name + "\n    diagram:\n      blocks:\n";
    std::string inner = "      connections:\n";
    const int first = j * kPerSub;
    int last = first;
    for (int k = first; k < (j + 1) * kPerSub && k < n; ++k) {
      text += ChainBlockText(k, "        ");
      if (k > first) inner += "        - \"" + ChainName(k - 1) + ".y -> " + ChainName(k) + ".u\"\n";
      last = k;
    }
    text += inner;
    if (j > 0) text += "      inputs: [{name: u, to: " + ChainName(first) + ".u}]\n";
    text += "      outputs: [{name: y, from: " + ChainName(last) + ".y}]\n";
    if (j > 0) connections += "  - \"d" + std::to_string(j - 1) + ".y -> " + name + ".u\"\n";
  }
  return text + connections;
}

template <std::unique_ptr<Diagram> (*Make)(int)>
void BM_BuildInCpp(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::unique_ptr<Diagram> d = Make(n);
    benchmark::DoNotOptimize(d.get());
  }
  state.counters["units"] = n;
}

template <std::string (*Text)(int), std::unique_ptr<Diagram> (*Make)(int)>
void BM_LoadFile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string path = TempPath("blocks_" + std::to_string(n) + ".yaml");
  WriteFileAtomically(path, Text(n), "bench_diagram_file");
  // The file must give the diagram the C++ builds.
  const io::BuiltDiagram check = io::BuildDiagram(io::LoadDiagramFile(path));
  if (check.diagram->leaves().size() != Make(n)->leaves().size()) {
    state.SkipWithError("the file and the C++ build differ");
    return;
  }
  for (auto _ : state) {
    const io::BuiltDiagram built = io::BuildDiagram(io::LoadDiagramFile(path));
    benchmark::DoNotOptimize(built.diagram.get());
  }
  std::filesystem::remove(path);
  state.counters["units"] = n;
}

BENCHMARK_TEMPLATE(BM_BuildInCpp, ChainInCpp)->Name("Chain/baseline")->Arg(1000)->Arg(10000)
    ->Unit(benchmark::kMillisecond)->MinTime(0.5)->MeasureProcessCPUTime();
BENCHMARK_TEMPLATE(BM_LoadFile, ChainFile, ChainInCpp)->Name("Chain/file")->Arg(1000)->Arg(10000)
    ->Unit(benchmark::kMillisecond)->MinTime(0.5)->MeasureProcessCPUTime();
BENCHMARK_TEMPLATE(BM_BuildInCpp, TreeInCpp)->Name("Tree/baseline")->Arg(10000)
    ->Unit(benchmark::kMillisecond)->MinTime(0.5)->MeasureProcessCPUTime();
BENCHMARK_TEMPLATE(BM_LoadFile, TreeFile, TreeInCpp)->Name("Tree/file")->Arg(10000)
    ->Unit(benchmark::kMillisecond)->MinTime(0.5)->MeasureProcessCPUTime();

}  // namespace
}  // namespace blockwork::bench

BLOCKWORK_BENCHMARK_MAIN()
