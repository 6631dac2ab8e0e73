#include <blockwork/framework/sundials/sundials_integrator.h>

#include <blockwork/framework/sundials/compiled_vector_ops.h>

#include <cvode/cvode.h>  // the return flags, which ARKODE numbers alike

#include <algorithm>

namespace blockwork::internal {

namespace {
// Meaning of the SUNDIALS return flags a step or a restart can give (CVODE
// and ARKODE share the numbering of these).
const char* FlagMeaning(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return "too many internal steps";
    case CV_TOO_MUCH_ACC: return "the requested accuracy cannot be reached (tolerances too tight)";
    case CV_ERR_FAILURE:
      return "the local error test failed repeatedly or with |h| = hmin (a discontinuity or "
             "non-smooth right-hand side?)";
    case CV_CONV_FAILURE:
      return "the nonlinear solver failed to converge repeatedly (stiff system with a "
             "non-stiff method, or a bad Jacobian?)";
    case CV_LINIT_FAIL: return "the linear solver failed to initialize";
    case CV_LSETUP_FAIL: return "the linear solver setup (Jacobian) failed";
    case CV_LSOLVE_FAIL: return "the linear solve failed";
    case CV_RHSFUNC_FAIL: return "the time-derivative evaluation failed unrecoverably";
    case CV_FIRST_RHSFUNC_ERR: return "the first time-derivative evaluation failed";
    case CV_REPTD_RHSFUNC_ERR: return "repeated recoverable time-derivative failures";
    case CV_UNREC_RHSFUNC_ERR: return "an unrecoverable time-derivative failure";
    case CV_RTFUNC_FAIL: return "a witness (root) function evaluation failed";
    case CV_ILL_INPUT: return "illegal input";
    case CV_TOO_CLOSE: return "the output time is too close to the current time";
    case CV_MEM_FAIL: return "memory allocation failed";
    default: return "integrator failure";
  }
}

IntegratorCounters Sum(const IntegratorCounters& a, const IntegratorCounters& b) {
  IntegratorCounters c;
  c.steps = a.steps + b.steps;
  c.rhs = a.rhs + b.rhs;
  c.jacobians = a.jacobians + b.jacobians;
  c.nonlinear_iterations = a.nonlinear_iterations + b.nonlinear_iterations;
  c.convergence_failures = a.convergence_failures + b.convergence_failures;
  c.error_test_failures = a.error_test_failures + b.error_test_failures;
  c.root_evals = a.root_evals + b.root_evals;
  return c;
}
}  // namespace

SundialsIntegrator::SundialsIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                       const double* x0, bool implicit)
    : config_(*setup.config), n_(setup.n), root_directions_(setup.root_directions), problem_(problem) {
  if (SUNContext_Create(nullptr, &sunctx_) != 0) throw Error("Simulator: SUNContext_Create failed");
  try {
    y_ = N_VNew_Serial(n_, sunctx_);
    dky_ = N_VNew_Serial(n_, sunctx_);
    if (y_ == nullptr || dky_ == nullptr) throw Error("Simulator: creating the SUNDIALS vectors failed");
    // The integrator clones y (and the clones copy the operations), so these
    // two reach every vector it works with.
    UseCompiledVectorOps(y_);
    UseCompiledVectorOps(dky_);
    Load(x0);
    if (setup.atol != nullptr) {
      abstol_ = N_VNew_Serial(n_, sunctx_);
      std::copy(setup.atol->data(), setup.atol->data() + n_, N_VGetArrayPointer(abstol_));
    }
    if (implicit) linear_solver_ = CreateLinearSolver(config_, problem_, t0, y_, sunctx_, &own_rhs_);
  } catch (...) {
    Free();
    throw;
  }
}

SundialsIntegrator::~SundialsIntegrator() { Free(); }  // the back-end has freed its integrator memory

void SundialsIntegrator::Free() {
  if (nls_) SUNNonlinSolFree(nls_);
  nls_ = nullptr;
  linear_solver_.reset();
  if (y_) N_VDestroy(y_);
  if (dky_) N_VDestroy(dky_);
  if (abstol_) N_VDestroy(abstol_);
  y_ = dky_ = abstol_ = nullptr;
  if (sunctx_) SUNContext_Free(&sunctx_);
  sunctx_ = nullptr;
}

void SundialsIntegrator::Check(int flag, const char* what) const {
  if (flag < 0)
    throw Error(std::string("Simulator: SUNDIALS setup call ") + what + " failed (flag " + std::to_string(flag) +
                "): " + sundials_message_);
}

void SundialsIntegrator::Bank() { banked_ = Sum(banked_, Segment()); }

void SundialsIntegrator::Load(const double* x) { std::copy(x, x + n_, N_VGetArrayPointer(y_)); }

IntegratorCounters SundialsIntegrator::counters() const {
  IntegratorCounters c = Sum(banked_, Segment());
  c.rhs += own_rhs_;
  return c;
}

std::optional<LinearSolverKind> SundialsIntegrator::linear_solver() const {
  if (!linear_solver_) return std::nullopt;
  return linear_solver_->kind;
}

std::string SundialsIntegrator::DescribeFlag(int flag) const {
  std::string text = FlagName(flag) + ": " + FlagMeaning(flag);
  if (!sundials_message_.empty()) text += ". SUNDIALS: " + sundials_message_;
  return text;
}

int SundialsIntegrator::Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
  auto& self = *static_cast<SundialsIntegrator*>(user);
  return self.problem_.Derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), false);
}

int SundialsIntegrator::Roots(double t, N_Vector y, double* g, void* user) {
  auto& self = *static_cast<SundialsIntegrator*>(user);
  return self.problem_.Witnesses(t, N_VGetArrayPointer(y), g);
}

int SundialsIntegrator::Jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1,
                                 N_Vector tmp2, N_Vector tmp3) {
  auto& self = *static_cast<SundialsIntegrator*>(user);
  self.ErrorWeights(tmp3);
  return self.linear_solver_->jacobian->Evaluate(self.problem_, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                                                 N_VGetArrayPointer(tmp3), N_VGetArrayPointer(tmp1),
                                                 N_VGetArrayPointer(tmp2), J, &self.own_rhs_);
}

void SundialsIntegrator::ErrorHandler(int code, const char* module, const char* function, char* msg, void* user) {
  if (code >= 0) return;  // warnings: not reported
  auto& self = *static_cast<SundialsIntegrator*>(user);
  self.sundials_message_ =
      std::string(module ? module : "") + "::" + (function ? function : "") + ": " + (msg ? msg : "");
}

std::unique_ptr<Integrator> CreateIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                             const double* x0) {
  switch (setup.config->integrator) {
    case IntegratorKind::kCvodeBdf:
    case IntegratorKind::kCvodeAdams: return CreateCvodeIntegrator(setup, problem, t0, x0);
    case IntegratorKind::kArkodeErk:
    case IntegratorKind::kArkodeEsdirk: return CreateArkodeIntegrator(setup, problem, t0, x0);
  }
  throw Error("Simulator: unknown IntegratorKind " + std::to_string(static_cast<int>(setup.config->integrator)));
}

}  // namespace blockwork::internal
