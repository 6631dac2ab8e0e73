#include <blockwork/framework/internal/config_checks.h>

#include <blockwork/framework/diagram.h>

#include <cmath>
#include <sstream>

namespace blockwork::internal {

std::string Num(double v, int precision) {
  if (std::isnan(v)) return "nan";  // the sign of a NaN means nothing
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

namespace {
// One absolute tolerance of one state or system, named `what`
// ("atol_per_state[3]", "atol_by_system['solo']").
void CheckAbsoluteTolerance(const std::string& what, double a, double rtol) {
  const std::string head = "SimulatorConfig." + what + " = " + Num(a) + " is invalid: ";
  if (!(std::isfinite(a) && a >= 0)) throw Error(head + "must be finite and >= 0");
  if (rtol == 0 && a == 0) throw Error(head + "must be > 0 when rtol = 0 (the error weight would be infinite)");
}
}  // namespace

Vector ResolveAbsoluteTolerances(const SimulatorConfig& config, const System& system) {
  const int nx = system.num_continuous_states();
  const Diagram* diagram = system.is_diagram() ? static_cast<const Diagram*>(&system) : nullptr;
  Vector atol_effective =
      config.atol_per_state.size() == nx ? config.atol_per_state : Vector::Constant(nx, config.atol);
  for (const auto& [path, a] : config.atol_by_system) {
    const std::string what = "SimulatorConfig.atol_by_system['" + path + "']";
    const System* target = nullptr;
    if (diagram != nullptr) {
      try {
        target = &diagram->GetSystemByPath(path);
      } catch (const Error& e) {
        throw Error(what + ": no such system in '" + system.name() + "' (" + e.what() + ")");
      }
    } else if (path == system.name()) {
      target = &system;
    } else {
      throw Error(what + ": no such system; the simulated system is the leaf '" + system.name() + "'");
    }
    if (target->num_continuous_states() == 0)
      throw Error(what + ": '" + target->path_name() + "' has no continuous state");
    CheckAbsoluteTolerance("atol_by_system['" + path + "']", a, config.rtol);
    for (const LeafSystem* leaf : target->leaves()) {
      const int n = leaf->num_continuous_states();
      if (n == 0) continue;
      const int offset = diagram != nullptr ? diagram->continuous_state_offset(*leaf) : 0;
      atol_effective.segment(offset, n).setConstant(a);
    }
  }
  return atol_effective;
}

void ValidateSimulatorConfig(const SimulatorConfig& c, int nx) {
  auto bad = [](const std::string& what, const std::string& value, const std::string& rule) {
    throw Error("SimulatorConfig." + what + " = " + value + " is invalid: " + rule);
  };
  if (!(std::isfinite(c.rtol) && c.rtol >= 0)) bad("rtol", Num(c.rtol), "must be finite and >= 0");
  if (!(std::isfinite(c.atol) && c.atol >= 0)) bad("atol", Num(c.atol), "must be finite and >= 0");
  if (c.atol_per_state.size() != 0) {
    if (c.atol_per_state.size() != nx)
      bad("atol_per_state", "(a vector of size " + std::to_string(c.atol_per_state.size()) + ")",
          "must be empty or have one entry per continuous state (" + std::to_string(nx) + ")");
    for (int i = 0; i < nx; ++i)
      CheckAbsoluteTolerance("atol_per_state[" + std::to_string(i) + "]", c.atol_per_state[i], c.rtol);
  } else {
    CheckAbsoluteTolerance("atol", c.atol, c.rtol);  // finite and >= 0 already: > 0 when rtol = 0
  }
  if (!(c.max_step >= 0)) bad("max_step", Num(c.max_step), "must be >= 0 (0: no limit)");
  if (!(std::isfinite(c.initial_step) && c.initial_step >= 0))
    bad("initial_step", Num(c.initial_step), "must be finite and >= 0 (0: chosen by the integrator)");
  if (c.max_steps <= 0) bad("max_steps", std::to_string(c.max_steps), "must be > 0");
  if (c.max_events <= 0) bad("max_events", std::to_string(c.max_events), "must be > 0");
  switch (c.integrator) {
    case IntegratorKind::kCvodeBdf:
    case IntegratorKind::kCvodeAdams:
    case IntegratorKind::kArkodeErk:
    case IntegratorKind::kArkodeEsdirk: break;
    default:
      bad("integrator", std::to_string(static_cast<int>(c.integrator)),
          "is not an IntegratorKind (kCvodeBdf, kCvodeAdams, kArkodeErk, kArkodeEsdirk)");
  }
  switch (c.linear_solver) {
    case LinearSolverKind::kDense:
    case LinearSolverKind::kBanded:
    case LinearSolverKind::kKlu:
    case LinearSolverKind::kAuto: break;
    default:
      bad("linear_solver", std::to_string(static_cast<int>(c.linear_solver)),
          "is not a LinearSolverKind (kDense, kBanded, kKlu, kAuto)");
  }
  if (c.max_bdf_order < 1 || c.max_bdf_order > 5)
    bad("max_bdf_order", std::to_string(c.max_bdf_order), "must be in 1..5");
  if (c.max_nonlinear_iterations < 0)
    bad("max_nonlinear_iterations", std::to_string(c.max_nonlinear_iterations),
        "must be >= 0 (0: the method's default)");
  if (!(std::isfinite(c.nonlinear_convergence_coefficient) && c.nonlinear_convergence_coefficient >= 0 &&
        c.nonlinear_convergence_coefficient <= 1))
    bad("nonlinear_convergence_coefficient", Num(c.nonlinear_convergence_coefficient),
        "must be 0 (the method's default) or in (0, 1] (a fraction of the local error tolerance)");
  if (!(std::isfinite(c.zeno_relative_interval) && c.zeno_relative_interval >= 0 && c.zeno_relative_interval < 1))
    bad("zeno_relative_interval", Num(c.zeno_relative_interval),
        "must be 0 (no Zeno guard) or in (0, 1) (a fraction of the simulated time)");
  if (c.linear_solver == LinearSolverKind::kBanded) {
    for (auto [name, w] : {std::pair<const char*, int>{"band_upper", c.band_upper},
                           std::pair<const char*, int>{"band_lower", c.band_lower}}) {
      if (w < -1 || (nx > 0 && w > nx - 1))
        bad(name, std::to_string(w),
            "must be -1 (derived) or in 0.." + std::to_string(std::max(nx - 1, 0)));
    }
  }
#ifndef BLOCKWORK_HAVE_KLU
  if (c.linear_solver == LinearSolverKind::kKlu)
    bad("linear_solver", "kKlu", "SUNDIALS was built without KLU; use kDense, kBanded or kAuto");
#endif
}

}  // namespace blockwork::internal
