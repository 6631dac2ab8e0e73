// The paper's closed loop (docs/performance.md, parts 2 and 3): the diagram
// of diagrams/paper_closed_loop.h (nominal, no trace logger) against the
// same 25 equations as one flat function (tests/support/closed_loop_flat.h).
//
//   RHS/<v>:     one evaluation of the 25 derivatives; v = flat, diagram.
//   RHSPaired/diagram: the same two, interleaved in windows of 64 calls
//                each (flat first in even windows, diagram first in odd
//                ones), so both are measured under the same load. This VM's
//                cores are shared with other tenants whose load changes from
//                second to second, and the diagram (more code, more branch
//                targets) slows down more under it (RHS/* gave 1.02–1.24 for
//                one build). The ratio is that of the fastest tenth of the
//                windows of each (the core to itself), paired_extra_ns
//                their difference; median_ratio is the median over all
//                windows of diagram / flat.
//   Run/<v>:     the 10 s scenario with the paper run's settings
//                (ClosedLoopOptions::Defaults(): CVODE BDF, rtol 1e-7,
//                atol 1e-9): steps, RHS and Jacobian evaluations, the
//                real-time factor (10 s / wall time).
//   Method/<m>/<rtol exponent>: the diagram with BDF (baseline), Adams,
//                explicit RK (ERK) and ESDIRK, atol = rtol / 100, over the
//                first second (BLOCKWORK_METHOD_HORIZON=10: the whole run;
//                ESDIRK only in MethodShort, the first 50 ms, rtol 1e-5);
//                the error of the tool position (max over ten sample
//                times) and of the final state against a tight run (BDF,
//                rtol 1e-10, atol 1e-12).
//   StepLimit/<group>: BDF at the default settings with the absolute
//                tolerance of one group of states raised 1000x: the group
//                whose tolerance limits the step size shows as fewer steps.
//   Defaults/<config>: candidate default settings (see RunDefaults), with
//                their accuracy against the tight run.
#include "bench_util.h"
#include "support/closed_loop_flat.h"
#include <blockwork/framework/simulator.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace blockwork::bench {
namespace {
using test::FlatClosedLoop;
using test::FlatClosedLoopSystem;

constexpr double kFinalTime = 10.0;

diagrams::ClosedLoop NominalLoop() {
  diagrams::ClosedLoopOptions o = diagrams::ClosedLoopOptions::Defaults();
  o.log = false;  // a logger adds publishes, not equations
  return diagrams::BuildClosedLoop(o);
}

/// The paper's uniform settings, the reference point of the Method, StepLimit
/// and Defaults families: the loop's defaults without the observer's own
/// absolute tolerance and with the integrator's own Newton settings (BDF,
/// rtol 1e-7, atol 1e-9 for every state, 3 iterations, coefficient 0.1).
SimulatorConfig UniformConfig(const diagrams::ClosedLoop& loop) {
  SimulatorConfig c = loop.options.simulator;
  c.atol_per_state.resize(0);
  c.atol_by_system.clear();
  c.max_nonlinear_iterations = 0;
  c.nonlinear_convergence_coefficient = 0.0;
  return c;
}

/// The loop's state after the initialization events (observer and filter
/// start at rest on their inputs), the flat system's initial state.
Vector InitialState(const diagrams::ClosedLoop& loop) {
  Simulator sim(*loop.diagram, loop.options.simulator);
  sim.Initialize();
  return sim.get_context().continuous_state();
}

// ---- RHS -------------------------------------------------------------------------

void BM_RhsFlat(benchmark::State& state) {
  const diagrams::ClosedLoop loop = NominalLoop();
  const FlatClosedLoop flat(loop);
  const Vector x0 = InitialState(loop);
  Vector xdot(25);
  double t = 0.3;
  for (auto _ : state) {
    flat.Derivatives(t, x0.data(), xdot.data());
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
}

void BM_RhsDiagram(benchmark::State& state) {
  const diagrams::ClosedLoop loop = NominalLoop();
  auto ctx = loop.diagram->CreateDefaultContext();
  ctx->get_mutable_continuous_state() = InitialState(loop);
  ctx->SetTime(0.3);
  Vector xdot(25);
  for (auto _ : state) {
    loop.diagram->CalcTimeDerivatives(*ctx, xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_RhsFlat)->Name("RHS/flat")->MinTime(0.3);
BENCHMARK(BM_RhsDiagram)->Name("RHS/diagram")->MinTime(0.3);


void BM_RhsPaired(benchmark::State& state) {
  const diagrams::ClosedLoop loop = NominalLoop();
  const FlatClosedLoop flat(loop);
  const Vector x0 = InitialState(loop);
  auto ctx = loop.diagram->CreateDefaultContext();
  ctx->get_mutable_continuous_state() = x0;
  const double t = 0.3;
  ctx->SetTime(t);
  Vector xdot_flat(25), xdot_diagram(25);
  constexpr int kWindow = 64;
  using Clock = std::chrono::steady_clock;
  // ns per call of `call` over one window.
  auto window_ns = [](auto&& call) {
    const auto start = Clock::now();
    for (int k = 0; k < kWindow; ++k) call();
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / kWindow;
  };
  auto time_flat = [&] {
    return window_ns([&] {
      flat.Derivatives(t, x0.data(), xdot_flat.data());
      benchmark::DoNotOptimize(xdot_flat.data());
      benchmark::ClobberMemory();
    });
  };
  auto time_diagram = [&] {
    return window_ns([&] {
      loop.diagram->CalcTimeDerivatives(*ctx, xdot_diagram);
      benchmark::DoNotOptimize(xdot_diagram.data());
      benchmark::ClobberMemory();
    });
  };
  std::vector<double> f_ns, d_ns, ratio;
  bool flat_first = true;
  for (auto _ : state) {
    double f, d;
    if (flat_first) { f = time_flat(); d = time_diagram(); }
    else { d = time_diagram(); f = time_flat(); }
    flat_first = !flat_first;
    f_ns.push_back(f);
    d_ns.push_back(d);
    ratio.push_back(d / f);
  }
  if ((xdot_flat - xdot_diagram).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + xdot_flat.cwiseAbs().maxCoeff()))
    state.SkipWithError("flat and diagram derivatives differ");
  // The fastest tenth of the windows: the core not shared at that moment.
  const double d_fast = Quantile(d_ns, 0.1), f_fast = Quantile(f_ns, 0.1);
  state.counters["paired_ns"] = d_fast;
  state.counters["paired_base_ns"] = f_fast;
  state.counters["paired_ratio"] = d_fast / f_fast;
  // The framework's share in time, which the ratio hides when the kernels change.
  state.counters["paired_extra_ns"] = d_fast - f_fast;
  // All windows: the typical ratio, including the windows under load.
  state.counters["median_ratio"] = Quantile(ratio, 0.5);
  state.counters["median_ns"] = Quantile(d_ns, 0.5);
  state.counters["median_base_ns"] = Quantile(f_ns, 0.5);
}
BENCHMARK(BM_RhsPaired)->Name("RHSPaired/diagram")->MinTime(1.0);

// ---- whole run ---------------------------------------------------------------------

struct RunResult {
  SimulatorStats stats;
  double wall_s{0.0};
  std::vector<robot::Vec2> tool;  // tool position at t_final * k / 10, k = 1..10
  Vector x_final;
};

/// Runs `system` (the loop's diagram, or the flat system) to t_final,
/// sampling the tool position ten times. `arm` is the arm's state offset.
RunResult Simulate(const System& system, const SimulatorConfig& config, const robot::ArmGeometry& g, int arm,
                   double t_final = kFinalTime) {
  RunResult r;
  const auto start = std::chrono::steady_clock::now();
  Simulator sim(system, config);
  for (int k = 1; k <= 10; ++k) {
    sim.AdvanceTo(t_final * k / 10.0);
    const auto x = sim.get_context().continuous_state();
    r.tool.push_back(robot::ForwardKinematics(g, robot::Vec2(x[arm], x[arm + 1])));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.stats = sim.stats();
  r.x_final = sim.get_context().continuous_state();
  return r;
}

void Report(benchmark::State& state, const RunResult& r, double t_final = kFinalTime) {
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac"] = static_cast<double>(r.stats.jacobian_evals);
  state.counters["err_fails"] = static_cast<double>(r.stats.error_test_failures);
  state.counters["nl_fails"] = static_cast<double>(r.stats.nonlinear_convergence_failures);
  state.counters["events"] = static_cast<double>(r.stats.events());
  state.counters["rt_factor"] = t_final / r.wall_s;
}

int ArmOffset(const diagrams::ClosedLoop& loop) {
  return loop.diagram->continuous_state_offset(*loop.arm);
}

void BM_RunFlat(benchmark::State& state) {
  const diagrams::ClosedLoop loop = NominalLoop();
  const FlatClosedLoopSystem flat(loop, InitialState(loop));
  // The loop gives the observer's tolerance by path; the flat system (same
  // state order) takes the resolved vector.
  SimulatorConfig c = loop.options.simulator;
  c.atol_per_state = Simulator(*loop.diagram, c).absolute_tolerances();
  c.atol_by_system.clear();
  RunResult r;
  for (auto _ : state) r = Simulate(flat, c, loop.options.arm.geometry, ArmOffset(loop));
  Report(state, r);
}

void BM_RunDiagram(benchmark::State& state) {
  const diagrams::ClosedLoop loop = NominalLoop();
  RunResult r;
  for (auto _ : state) r = Simulate(*loop.diagram, loop.options.simulator, loop.options.arm.geometry, ArmOffset(loop));
  Report(state, r);
}

BENCHMARK(BM_RunFlat)->Name("Run/flat")->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_RunDiagram)->Name("Run/diagram")->Unit(benchmark::kMillisecond)->Iterations(2);

// ---- methods and accuracy ----------------------------------------------------------

/// The comparison methods run over the first second by default (the start
/// transient, first contact and a velocity reversal: the hard part); set
/// BLOCKWORK_METHOD_HORIZON=10 for the whole scenario (minutes: ESDIRK
/// alone takes several).
double MethodHorizon() {
  const char* h = std::getenv("BLOCKWORK_METHOD_HORIZON");
  return h ? std::atof(h) : 1.0;
}

/// BDF at rtol 1e-10, atol 1e-12 over `t_final` (computed once per horizon).
const RunResult& TightReference(double t_final) {
  static std::map<double, RunResult> cache;
  auto it = cache.find(t_final);
  if (it == cache.end()) {
    const diagrams::ClosedLoop loop = NominalLoop();
    SimulatorConfig c = UniformConfig(loop);
    c.rtol = 1e-10;
    c.atol = 1e-12;
    it = cache.emplace(t_final, Simulate(*loop.diagram, c, loop.options.arm.geometry, ArmOffset(loop), t_final)).first;
  }
  return it->second;
}

void Accuracy(benchmark::State& state, const RunResult& r, double t_final = kFinalTime) {
  const RunResult& ref = TightReference(t_final);
  double tool = 0.0;
  for (size_t k = 0; k < ref.tool.size() && k < r.tool.size(); ++k)
    tool = std::max(tool, (r.tool[k] - ref.tool[k]).cwiseAbs().maxCoeff());
  double rel = 0.0;
  for (int i = 0; i < ref.x_final.size(); ++i)
    rel = std::max(rel, std::abs(r.x_final[i] - ref.x_final[i]) / std::max(std::abs(ref.x_final[i]), 1e-3));
  state.counters["err_tool_m"] = tool;
  state.counters["err_state_rel"] = rel;
}

void RunMethod(benchmark::State& state, IntegratorKind kind, double horizon) {
  const diagrams::ClosedLoop loop = NominalLoop();
  SimulatorConfig c = UniformConfig(loop);
  c.integrator = kind;
  c.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  c.atol = c.rtol * 1e-2;
  RunResult r;
  for (auto _ : state) {
    try {
      r = Simulate(*loop.diagram, c, loop.options.arm.geometry, ArmOffset(loop), horizon);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  Report(state, r, horizon);
  Accuracy(state, r, horizon);
  state.counters["horizon_s"] = horizon;
}

void BM_Bdf(benchmark::State& s) { RunMethod(s, IntegratorKind::kCvodeBdf, MethodHorizon()); }
void BM_Adams(benchmark::State& s) { RunMethod(s, IntegratorKind::kCvodeAdams, MethodHorizon()); }
void BM_Erk(benchmark::State& s) { RunMethod(s, IntegratorKind::kArkodeErk, MethodHorizon()); }
// ESDIRK fails its Newton iteration on almost every step here (see
// docs/performance.md), so in the default run all four methods are also
// compared over the first 50 ms only (MethodShort).
constexpr double kShortHorizon = 0.05;
void BM_BdfShort(benchmark::State& s) { RunMethod(s, IntegratorKind::kCvodeBdf, kShortHorizon); }
void BM_AdamsShort(benchmark::State& s) { RunMethod(s, IntegratorKind::kCvodeAdams, kShortHorizon); }
void BM_ErkShort(benchmark::State& s) { RunMethod(s, IntegratorKind::kArkodeErk, kShortHorizon); }
void BM_EsdirkShort(benchmark::State& s) { RunMethod(s, IntegratorKind::kArkodeEsdirk, kShortHorizon); }

void Tolerances(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(1);
  for (int e : {5, 7}) b->Arg(e);  // rtol 1e-5, 1e-7
}
BENCHMARK(BM_Bdf)->Name("Method/bdf")->Apply(Tolerances);
BENCHMARK(BM_Adams)->Name("Method/adams")->Apply(Tolerances);
BENCHMARK(BM_Erk)->Name("Method/erk")->Apply(Tolerances);
BENCHMARK(BM_BdfShort)->Name("MethodShort/bdf")->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AdamsShort)->Name("MethodShort/adams")->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ErkShort)->Name("MethodShort/erk")->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_EsdirkShort)->Name("MethodShort/esdirk")->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);

// ---- what limits the step ---------------------------------------------------------

void RunStepLimit(benchmark::State& state, const std::string& group) {
  const diagrams::ClosedLoop loop = NominalLoop();
  const Diagram& d = *loop.diagram;
  SimulatorConfig c = UniformConfig(loop);
  if (group != "baseline") {
    std::map<std::string, const System*> leaves = {
        {"arm_q", loop.arm},
        {"arm_theta", loop.arm},
        {"p_hat", loop.rigid},
        {"tau_md_filter", &loop.controller->GetSubsystemByName("tau_md_filter")},
        {"observer", loop.observer},
        {"mrac", loop.mrac}};
    const System* leaf = leaves.at(group);
    int begin = d.continuous_state_offset(*leaf);
    int size = leaf->num_continuous_states();
    if (group == "arm_q") size = 4;                   // q, q̇
    if (group == "arm_theta") begin += 4, size = 4;  // θ, θ̇
    c.atol_per_state = Vector::Constant(25, c.atol);
    c.atol_per_state.segment(begin, size) *= 1000.0;
  }
  RunResult r;
  for (auto _ : state) r = Simulate(d, c, loop.options.arm.geometry, ArmOffset(loop));
  Report(state, r);
  Accuracy(state, r);
}

// ---- candidate defaults -------------------------------------------------------------

/// Largest |x_i| over a run at the paper's settings: the size of each state.
Vector StateScale(const diagrams::ClosedLoop& loop) {
  Simulator sim(*loop.diagram, loop.options.simulator);
  Vector scale = Vector::Zero(25);
  sim.set_monitor([&](const Context& c) {
    scale = scale.cwiseMax(c.continuous_state().cwiseAbs());
    return MonitorStatus::Continue();
  });
  sim.AdvanceTo(kFinalTime);
  return scale;
}

/// "baseline": UniformConfig (the paper's settings, BDF, rtol 1e-7, atol
/// 1e-9); "default": ClosedLoopOptions::Defaults() as built (what the paper
/// run uses); "observer<e>": baseline with atol 1e-e on the observer's four
/// states; "newton<k>": baseline with k Newton iterations (coefficient 0.1);
/// "observer<e>_newton<k>": both; "rtol<e>": BDF, rtol 1e-e, atol rtol/100;
/// "scaled<e>": BDF, rtol 1e-e, atol_i = rtol * max(size of state i, 1e-3):
/// each state's absolute tolerance follows its own size.
void RunDefaults(benchmark::State& state, const std::string& config) {
  const diagrams::ClosedLoop loop = NominalLoop();
  SimulatorConfig c = config == "default" ? loop.options.simulator : UniformConfig(loop);
  const auto observer = config.find("observer");
  const auto newton = config.find("newton");
  if (observer != std::string::npos || newton != std::string::npos) {
    if (observer != std::string::npos) {
      const Diagram& d = *loop.diagram;
      c.atol_per_state = Vector::Constant(25, c.atol);
      c.atol_per_state.segment(d.continuous_state_offset(*loop.observer), 4)
          .setConstant(std::pow(10.0, -std::stod(config.substr(observer + 8))));
    }
    if (newton != std::string::npos) c.max_nonlinear_iterations = std::stoi(config.substr(newton + 6));
    if (const auto o = config.find("order"); o != std::string::npos) c.max_bdf_order = std::stoi(config.substr(o + 5));
    if (const auto k = config.find("coef"); k != std::string::npos)
      c.nonlinear_convergence_coefficient = 0.1 * std::stoi(config.substr(k + 4));
  } else if (config != "baseline" && config != "default") {
    const bool scaled = config.find("scaled") != std::string::npos;
    c.rtol = std::pow(10.0, -std::stod(config.substr(config.find_first_of("0123456789"))));
    c.atol = c.rtol * 1e-2;
    if (config.rfind("esdirk", 0) == 0) c.integrator = IntegratorKind::kArkodeEsdirk;
    if (scaled) c.atol_per_state = c.rtol * StateScale(loop).cwiseMax(1e-3);
  }
  RunResult r;
  for (auto _ : state) {
    try {
      r = Simulate(*loop.diagram, c, loop.options.arm.geometry, ArmOffset(loop));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  Report(state, r);
  Accuracy(state, r);
}

void RegisterStepLimits() {
  // scaled5 is left out: it stalls at t = 1.003 s (more than 5e6 steps).
  for (const char* g : {"baseline", "default", "observer6", "observer5", "observer4", "newton5", "newton10",
                        "observer6_newton10", "observer5_newton10", "observer6_newton10_order3",
                        "observer6_newton10_order4", "observer6_newton10_coef3", "observer6_newton5",
                        "rtol5", "rtol6", "scaled6", "scaled7"})
    benchmark::RegisterBenchmark((std::string("Defaults/") + g).c_str(),
                                 [g](benchmark::State& s) { RunDefaults(s, g); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  for (const char* g : {"baseline", "arm_q", "arm_theta", "p_hat", "tau_md_filter", "observer", "mrac"})
    benchmark::RegisterBenchmark((std::string("StepLimit/") + g).c_str(),
                                 [g](benchmark::State& s) { RunStepLimit(s, g); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
}

}  // namespace
}  // namespace blockwork::bench

int main(int argc, char** argv) {
  blockwork::bench::RegisterStepLimits();
  return blockwork::bench::RunWithSummary(argc, argv);
}
