// What the CVODE and ARKODE back-ends share: the SUNDIALS context and
// vectors (with the compiled vector operations), the tolerances, the Newton
// linear solver, the callbacks into the OdeProblem, the error messages, and
// the counters, banked at every restart so that they survive it. Internal.
#pragma once

#include <blockwork/framework/sundials/integrator.h>
#include <blockwork/framework/sundials/linear_solver.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <memory>
#include <optional>
#include <string>

namespace blockwork::internal {

class SundialsIntegrator : public Integrator {
 public:
  ~SundialsIntegrator() override;
  IntegratorCounters counters() const final;
  std::optional<LinearSolverKind> linear_solver() const final;
  std::string DescribeFlag(int flag) const final;

 protected:
  /// Creates the context and the vectors (y holding x0) and, for `implicit`
  /// methods, the linear solver (which may probe `problem` at (t0, x0)).
  SundialsIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0, const double* x0, bool implicit);

  /// Throws a blockwork::Error when a SUNDIALS setup call failed.
  void Check(int flag, const char* what) const;
  /// Adds the current segment's counters to the banked ones (SUNDIALS
  /// restarts its own on ReInit).
  void Bank();
  /// Copies x into y.
  void Load(const double* x);

  /// The counters of the current segment, as SUNDIALS reports them.
  virtual IntegratorCounters Segment() const = 0;
  /// SUNDIALS' name of a return flag.
  virtual std::string FlagName(int flag) const = 0;
  /// The integrator's error weights, into w (for the KLU Jacobian).
  virtual void ErrorWeights(N_Vector w) const = 0;

  // SUNDIALS callbacks; user data is the SundialsIntegrator.
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* user);
  static int Roots(double t, N_Vector y, double* g, void* user);
  static int Jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector tmp2,
                      N_Vector tmp3);
  static void ErrorHandler(int code, const char* module, const char* function, char* msg, void* user);

  const SimulatorConfig& config_;
  const int n_;
  const std::vector<int> root_directions_;
  OdeProblem& problem_;
  SUNContext sunctx_{nullptr};
  N_Vector y_{nullptr}, dky_{nullptr}, abstol_{nullptr};  // abstol_: per-state tolerances only
  SUNNonlinearSolver nls_{nullptr};
  std::unique_ptr<LinearSolver> linear_solver_;
  long own_rhs_{0};  // evaluations SUNDIALS does not count: the sparsity probe, the KLU Jacobian

 private:
  void Free();  // what exists of the above, once
  IntegratorCounters banked_;
  std::string sundials_message_;
};

/// The back-ends (CreateIntegrator picks one by config->integrator).
std::unique_ptr<Integrator> CreateCvodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                                  const double* x0);
std::unique_ptr<Integrator> CreateArkodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                                   const double* x0);

}  // namespace blockwork::internal
