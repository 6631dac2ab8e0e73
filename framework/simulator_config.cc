#include <blockwork/framework/simulator_config.h>

#include <blockwork/framework/system.h>

#include <sstream>

namespace blockwork {

std::string to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kCvodeBdf: return "cvode_bdf";
    case IntegratorKind::kCvodeAdams: return "cvode_adams";
    case IntegratorKind::kArkodeErk: return "arkode_erk";
    case IntegratorKind::kArkodeEsdirk: return "arkode_esdirk";
  }
  return "unknown";
}

std::string to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kDense: return "dense";
    case LinearSolverKind::kBanded: return "banded";
    case LinearSolverKind::kKlu: return "klu";
    case LinearSolverKind::kAuto: return "auto";
  }
  return "unknown";
}

std::string to_string(const SimulatorStats& s) {
  std::ostringstream os;
  os << "steps=" << s.steps << " rhs_evals=" << s.rhs_evals << " jacobian_evals=" << s.jacobian_evals
     << " nonlinear_iterations=" << s.nonlinear_iterations
     << " nonlinear_convergence_failures=" << s.nonlinear_convergence_failures
     << " error_test_failures=" << s.error_test_failures << " root_function_evals=" << s.root_function_evals
     << " discrete_updates=" << s.discrete_updates << " witness_events=" << s.witness_events
     << " breakpoints=" << s.breakpoints << " reinitializations=" << s.reinitializations;
  return os.str();
}

IntegratorKind IntegratorKindFromString(const std::string& name) {
  if (name == "bdf" || name == "cvode_bdf") return IntegratorKind::kCvodeBdf;
  if (name == "adams" || name == "cvode_adams") return IntegratorKind::kCvodeAdams;
  if (name == "erk" || name == "arkode_erk") return IntegratorKind::kArkodeErk;
  if (name == "esdirk" || name == "arkode_esdirk") return IntegratorKind::kArkodeEsdirk;
  throw Error("Unknown integrator '" + name + "'; valid names: " +
              QuoteList({"bdf", "adams", "erk", "esdirk", "cvode_bdf", "cvode_adams",
                         "arkode_erk", "arkode_esdirk"}));
}

}  // namespace blockwork
