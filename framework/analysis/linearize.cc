#include <blockwork/framework/analysis/linearize.h>

#include <blockwork/framework/internal/config_checks.h>
#include <blockwork/framework/leaf_system.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <complex>
#include <set>

namespace blockwork {

namespace {

// Every digit: a step or a slope in a message must be the one used.
std::string Text(double x) { return internal::Num(x, 17); }

// The state Linearize differentiates: continuous, or the discrete state of a
// purely discrete system; `period` is 0 for continuous.
struct StateChoice {
  bool discrete{false};
  double period{0.0};
};

StateChoice ChooseState(const System& system) {
  if (system.num_continuous_states() > 0 || system.num_discrete_states() == 0) return {};
  std::set<double> periods;
  std::string listing;
  for (const LeafSystem* leaf : system.leaves()) {
    for (const LeafSystem::EventTiming& t : leaf->periodic_discrete_updates()) {
      if (periods.insert(t.period).second)
        listing += (listing.empty() ? "" : ", ") + Text(t.period) + " (system '" + leaf->path_name() + "')";
    }
  }
  if (periods.empty()) return {};  // discrete state changed by events only: held, like a hybrid system's
  if (periods.size() > 1)
    throw Error("Linearize: system '" + system.path_name() +
                "' is purely discrete but its discrete updates have different periods: " + listing +
                "; a single-rate linearization needs one period");
  return {true, *periods.begin()};
}

const Context& LeafContext(const Context& root, const LeafSystem& leaf) {
  return &root.system() == &leaf ? root : root.GetSubsystemContext(leaf);
}

// Evaluates the state function and the listed outputs on a scratch context.
class Evaluator {
 public:
  Evaluator(const System& system, const Context& context, const std::vector<InputPortIndex>& inputs,
            const std::vector<OutputPortIndex>& outputs, StateChoice choice)
      : system_(system), inputs_(inputs), outputs_(outputs), choice_(choice), scratch_(context.Clone()) {
    for (InputPortIndex u : inputs_) m_ += system_.get_input_port(u).size();
    for (OutputPortIndex y : outputs_) p_ += system_.get_output_port(y).size();
    n_ = choice_.discrete ? system_.num_discrete_states() : system_.num_continuous_states();
    for (const LeafSystem* leaf : system_.leaves()) {
      for (int i = 0; i < static_cast<int>(leaf->witness_functions().size()); ++i) witnesses_.push_back({leaf, i});
    }
  }

  int n() const { return n_; }
  int m() const { return m_; }
  int p() const { return p_; }

  // z = [x; u]: writes the state function into `f` (size n) and the outputs into `y` (size p).
  void Eval(const Vector& z, Vector* f, Vector* y, Vector* witness_values) {
    Context& c = *scratch_;
    if (choice_.discrete) c.get_mutable_discrete_state() = z.head(n_);
    else c.get_mutable_continuous_state() = z.head(n_);
    int k = n_;
    for (InputPortIndex u : inputs_) {
      const int size = system_.get_input_port(u).size();
      c.FixInputPortValue(u, z.segment(k, size));
      k += size;
    }
    f->resize(n_);
    if (choice_.discrete) {
      int offset = 0;
      for (const LeafSystem* leaf : system_.leaves()) {
        const int size = leaf->num_discrete_states();
        if (size > 0) {
          const EventStatus status = leaf->CalcDiscreteUpdate(LeafContext(c, *leaf), f->segment(offset, size));
          if (status.failed())
            throw Error("Linearize: the discrete update of system '" + leaf->path_name() + "' failed: " +
                        status.message());
        }
        offset += size;
      }
    } else if (n_ > 0) {
      system_.CalcTimeDerivatives(c, *f);
    }
    y->resize(p_);
    k = 0;
    for (OutputPortIndex out : outputs_) {
      const int size = system_.get_output_port(out).size();
      system_.CalcOutput(c, out, y->segment(k, size));
      k += size;
    }
    witness_values->resize(static_cast<Eigen::Index>(witnesses_.size()));
    for (std::size_t w = 0; w < witnesses_.size(); ++w) {
      const LeafSystem& leaf = *witnesses_[w].leaf;
      (*witness_values)[static_cast<Eigen::Index>(w)] = leaf.CalcWitnessValue(LeafContext(c, leaf), witnesses_[w].index);
    }
  }

  struct Witness {
    const LeafSystem* leaf;
    int index;
  };
  const std::vector<Witness>& witnesses() const { return witnesses_; }

 private:
  const System& system_;
  const std::vector<InputPortIndex>& inputs_;
  const std::vector<OutputPortIndex>& outputs_;
  StateChoice choice_;
  std::unique_ptr<Context> scratch_;
  int n_{0}, m_{0}, p_{0};
  std::vector<Witness> witnesses_;
};


std::string WitnessPorts(const LeafSystem& leaf, int index) {
  std::string ports;
  for (InputPortIndex u : leaf.witness_functions()[index].inputs)
    ports += (ports.empty() ? "" : ",") + leaf.get_input_port(u).name();
  return ports;
}

void CheckFiniteEntries(const Matrix& M, const char* name, const std::vector<std::string>& rows,
                        const std::vector<std::string>& cols, const System& system) {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (!std::isfinite(M(i, j)))
        throw Error("Linearize: system '" + system.path_name() + "': " + name + "(" + std::to_string(i) + ", " +
                    std::to_string(j) + ") is " + Text(M(i, j)) + " (" + rows[i] + " by " + cols[j] +
                    "); the system is not differentiable there");
}

}  // namespace

std::vector<std::string> ContinuousStateNames(const System& system) {
  std::vector<std::string> names;
  for (const LeafSystem* leaf : system.leaves())
    for (int i = 0; i < leaf->num_continuous_states(); ++i)
      names.push_back(leaf->path_name() + "." + leaf->continuous_state_name(i));
  return names;
}

std::vector<std::string> DiscreteStateNames(const System& system) {
  std::vector<std::string> names;
  for (const LeafSystem* leaf : system.leaves())
    for (int i = 0; i < leaf->num_discrete_states(); ++i) names.push_back(leaf->path_name() + ".xd" + std::to_string(i));
  return names;
}

Linearization Linearize(const System& system, const Context& context, const std::vector<InputPortIndex>& inputs,
                        const std::vector<OutputPortIndex>& outputs, const LinearizeOptions& options) {
  if (&context.system() != &system || !context.is_root())
    throw Error("Linearize: the context is not a root context of system '" + system.path_name() + "'");
  if (!(options.relative_step > 0.0) || !std::isfinite(options.relative_step))
    throw Error("Linearize: relative_step is " + Text(options.relative_step) + "; expected a finite number > 0");
  if (options.max_step_reductions < -1 || options.max_step_reductions > 20)
    throw Error("Linearize: max_step_reductions is " + std::to_string(options.max_step_reductions) +
                "; expected -1 (no check) to 20");
  if (!(options.step_check_tolerance > 0.0) || !std::isfinite(options.step_check_tolerance))
    throw Error("Linearize: step_check_tolerance is " + Text(options.step_check_tolerance) +
                "; expected a finite number > 0");
  std::set<int> seen_in, seen_out;
  for (InputPortIndex u : inputs) {
    if (u < 0 || u >= system.num_input_ports())
      throw Error("Linearize: system '" + system.path_name() + "' has no input port " + std::to_string(u) +
                  " (it has " + std::to_string(system.num_input_ports()) + ")");
    const std::string& name = system.get_input_port(u).name();
    if (!seen_in.insert(u).second) throw Error("Linearize: input port '" + name + "' is listed twice");
    if (!context.has_input_value(u))
      throw Error("Linearize: input port '" + name + "' of system '" + system.path_name() +
                  "' has no value in the context; fix it at the operating point (FixInputPortValue)");
  }
  for (OutputPortIndex y : outputs) {
    if (y < 0 || y >= system.num_output_ports())
      throw Error("Linearize: system '" + system.path_name() + "' has no output port " + std::to_string(y) +
                  " (it has " + std::to_string(system.num_output_ports()) + ")");
    if (!seen_out.insert(y).second)
      throw Error("Linearize: output port '" + system.get_output_port(y).name() + "' is listed twice");
  }

  const StateChoice choice = ChooseState(system);
  Evaluator eval(system, context, inputs, outputs, choice);
  const int n = eval.n(), m = eval.m(), p = eval.p();

  Vector z(n + m);
  z.head(n) = choice.discrete ? Vector(context.discrete_state()) : Vector(context.continuous_state());
  int k = n;
  for (InputPortIndex u : inputs) {
    const int size = system.get_input_port(u).size();
    z.segment(k, size) = context.input(u);
    k += size;
  }

  const std::vector<std::string> state_names =
      choice.discrete ? DiscreteStateNames(system) : ContinuousStateNames(system);
  std::vector<std::string> columns = state_names, rows = state_names;
  for (InputPortIndex u : inputs)
    for (int i = 0; i < system.get_input_port(u).size(); ++i)
      columns.push_back("input '" + system.get_input_port(u).name() + "'[" + std::to_string(i) + "]");
  for (OutputPortIndex y : outputs)
    for (int i = 0; i < system.get_output_port(y).size(); ++i)
      rows.push_back("output '" + system.get_output_port(y).name() + "'[" + std::to_string(i) + "]");
  for (int j = 0; j < n + m; ++j)
    if (!std::isfinite(z[j]))
      throw Error("Linearize: system '" + system.path_name() + "': the operating point's " + columns[j] + " is " +
                  Text(z[j]) + "; expected a finite value");

  Vector f0, y0, g0;
  eval.Eval(z, &f0, &y0, &g0);
  std::vector<bool> flagged(static_cast<std::size_t>(g0.size()), false);
  for (Eigen::Index w = 0; w < g0.size(); ++w) flagged[static_cast<std::size_t>(w)] = g0[w] == 0.0;

  // Column j by central differences with step h (rounded so z_j +- h is
  // exact); witnesses that change sign on either side are flagged.
  Vector f_plus, y_plus, g_plus, f_minus, y_minus, g_minus;
  auto column = [&](int j, double h) {
    const double zj = z[j];
    Vector z_step = z;
    z_step[j] = zj + h;
    const double h_plus = z_step[j] - zj;
    eval.Eval(z_step, &f_plus, &y_plus, &g_plus);
    z_step[j] = zj - h;
    const double h_minus = zj - z_step[j];
    eval.Eval(z_step, &f_minus, &y_minus, &g_minus);
    for (Eigen::Index w = 0; w < g0.size(); ++w) {
      const bool sign0 = g0[w] > 0.0;
      if ((g_plus[w] > 0.0) != sign0 || (g_minus[w] > 0.0) != sign0 || g_plus[w] == 0.0 || g_minus[w] == 0.0)
        flagged[static_cast<std::size_t>(w)] = true;
    }
    Vector col(n + p);
    col.head(n) = (f_plus - f_minus) / (h_plus + h_minus);
    col.tail(p) = (y_plus - y_minus) / (h_plus + h_minus);
    return col;
  };
  Vector v0(n + p);
  v0 << f0, y0;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  // The worst row where steps h and h/8 disagree beyond rounding, or -1.
  auto disagreement = [&](const Vector& a, const Vector& b, double small_h) {
    Eigen::Index worst = -1;
    double worst_ratio = 1.0;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const double tol = options.step_check_tolerance * std::max(std::abs(a[i]), std::abs(b[i])) +
                         1e3 * kEps * (1.0 + std::abs(v0[i])) / small_h;
      const double ratio = std::abs(a[i] - b[i]) / tol;
      if (!(ratio <= worst_ratio)) worst = i, worst_ratio = ratio;
    }
    return worst;
  };

  Matrix J(n + p, n + m);
  struct StepNote {
    int column, reductions;
    bool consistent;
    Eigen::Index row;
    double coarse, fine, h;
  };
  std::vector<StepNote> step_notes;
  for (int j = 0; j < n + m; ++j) {
    double h = options.relative_step * std::max(1.0, std::abs(z[j]));
    Vector coarse = column(j, h);
    if (options.max_step_reductions >= 0) {
      int reductions = 0;
      Eigen::Index first_row = -1;
      double first_coarse = 0.0, first_fine = 0.0;
      for (;;) {
        const Vector fine = column(j, h / 8.0);
        const Eigen::Index row = disagreement(coarse, fine, h / 8.0);
        if (row < 0) break;
        if (first_row < 0) first_row = row, first_coarse = coarse[row], first_fine = fine[row];
        if (reductions == options.max_step_reductions) {
          step_notes.push_back({j, reductions, false, first_row, first_coarse, first_fine, h});
          first_row = -2;
          break;
        }
        coarse = fine;
        h /= 8.0;
        ++reductions;
      }
      if (first_row >= 0) step_notes.push_back({j, reductions, true, first_row, first_coarse, first_fine, h});
    }
    J.col(j) = coarse;
  }

  Linearization lin;
  lin.A = J.topLeftCorner(n, n);
  lin.B = J.topRightCorner(n, m);
  lin.C = J.bottomLeftCorner(p, n);
  lin.D = J.bottomRightCorner(p, m);
  lin.period = choice.period;
  lin.state_names = state_names;
  CheckFiniteEntries(J, "the Jacobian [A B; C D] entry ", rows, columns, system);

  for (const StepNote& note : step_notes) {
    const std::string& col = columns[static_cast<std::size_t>(note.column)];
    const bool is_input = note.column >= n;
    std::string block = system.path_name(), port;
    if (is_input) {
      port = col.substr(col.find('\'') + 1);
      port = port.substr(0, port.find('\''));
    } else {
      block = col.substr(0, col.rfind('.'));
    }
    std::string reason = "the slopes by " + col + " change when the difference step is cut to an eighth (" +
                         rows[static_cast<std::size_t>(note.row)] + ": " + Text(note.coarse) + ", then " +
                         Text(note.fine) + "): a boundary layer or kink downstream of it is narrower than the step; ";
    reason += note.consistent ? "after " + std::to_string(note.reductions) + " cut(s) the steps " + Text(note.h) +
                                    " and " + Text(note.h / 8.0) + " agree, and the column uses " + Text(note.h)
                              : "no step down to " + Text(note.h / 8.0) +
                                    " agrees with the next: the system is not differentiable there";
    lin.warnings.push_back({block, port, reason});
  }
  for (std::size_t w = 0; w < flagged.size(); ++w) {
    if (!flagged[w]) continue;
    const auto& witness = eval.witnesses()[w];
    const std::string& name = witness.leaf->witness_functions()[witness.index].name;
    lin.warnings.push_back(
        {witness.leaf->path_name(), WitnessPorts(*witness.leaf, witness.index),
         "witness function '" + name + "' is " + Text(g0[static_cast<Eigen::Index>(w)]) +
             " at the operating point and changes sign (or is zero) within the difference step: the point sits on a "
             "switch of this block, so its slopes mix both sides"});
  }
  return lin;
}

Linearization Linearize(const System& system, const Context& context, const LinearizeOptions& options) {
  std::vector<InputPortIndex> inputs;
  std::vector<OutputPortIndex> outputs;
  for (int i = 0; i < system.num_input_ports(); ++i) inputs.push_back(InputPortIndex(i));
  for (int i = 0; i < system.num_output_ports(); ++i) outputs.push_back(OutputPortIndex(i));
  return Linearize(system, context, inputs, outputs, options);
}

namespace {

// The eigen-decomposition of A, checked, with pairs ordered by decreasing
// real part, then decreasing imaginary part.
EigenPairs SortedEigen(const char* caller, const Matrix& A, bool vectors) {
  if (A.rows() != A.cols())
    throw Error(std::string(caller) + ": the matrix is " + std::to_string(A.rows()) + "x" +
                std::to_string(A.cols()) + "; expected a square matrix");
  if (!A.allFinite()) throw Error(std::string(caller) + ": the matrix has a non-finite entry");
  EigenPairs out;
  if (A.size() == 0) return out;
  Eigen::EigenSolver<Matrix> solver(A, vectors);
  if (solver.info() != Eigen::Success) throw Error(std::string(caller) + ": the QR iteration did not converge");
  const Eigen::VectorXcd values = solver.eigenvalues();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&values](Eigen::Index a, Eigen::Index b) {
    return values[a].real() != values[b].real() ? values[a].real() > values[b].real()
                                                : values[a].imag() > values[b].imag();
  });
  out.values.resize(values.size());
  for (Eigen::Index k = 0; k < values.size(); ++k) out.values[k] = values[order[static_cast<std::size_t>(k)]];
  if (vectors) {
    const Eigen::MatrixXcd V = solver.eigenvectors();
    out.vectors.resize(V.rows(), V.cols());
    for (Eigen::Index k = 0; k < values.size(); ++k) out.vectors.col(k) = V.col(order[static_cast<std::size_t>(k)]);
  }
  return out;
}

}  // namespace

Eigen::VectorXcd Eigenvalues(const Matrix& A) { return SortedEigen("Eigenvalues", A, false).values; }

EigenPairs EigenDecomposition(const Matrix& A) { return SortedEigen("EigenDecomposition", A, true); }

Vector FrequencyResponseData::Magnitude(int output, int input) const {
  Vector out(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) out[k] = std::abs(response[static_cast<std::size_t>(k)](output, input));
  return out;
}

Vector FrequencyResponseData::Phase(int output, int input) const {
  Vector out(omega.size());
  constexpr double kPi = 3.14159265358979323846;
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    double phase = std::arg(response[static_cast<std::size_t>(k)](output, input));
    if (k > 0) phase += 2.0 * kPi * std::round((out[k - 1] - phase) / (2.0 * kPi));  // unwrap
    out[k] = phase;
  }
  return out;
}

FrequencyResponseData FrequencyResponse(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
                                        const Vector& omega, double period) {
  const Eigen::Index n = A.rows();
  auto shape = [](const Matrix& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); };
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() || D.cols() != B.cols())
    throw Error("FrequencyResponse: inconsistent shapes A " + shape(A) + ", B " + shape(B) + ", C " + shape(C) +
                ", D " + shape(D) + "; expected A n x n, B n x m, C p x n, D p x m");
  if (!(period >= 0.0) || !std::isfinite(period))
    throw Error("FrequencyResponse: period is " + Text(period) + "; expected 0 (continuous) or a finite period > 0");
  FrequencyResponseData data;
  data.omega = omega;
  data.response.reserve(static_cast<std::size_t>(omega.size()));
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>(), Bc = B.cast<std::complex<double>>();
  const Eigen::MatrixXcd Cc = C.cast<std::complex<double>>(), Dc = D.cast<std::complex<double>>();
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const double w = omega[k];
    if (!(w >= 0.0) || !std::isfinite(w))
      throw Error("FrequencyResponse: omega[" + std::to_string(k) + "] is " + Text(w) + "; expected finite and >= 0");
    const std::complex<double> s = period > 0.0 ? std::exp(std::complex<double>(0.0, w * period))
                                                : std::complex<double>(0.0, w);
    if (n == 0) {
      data.response.push_back(Dc);
      continue;
    }
    const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - Ac;
    const Eigen::FullPivLU<Eigen::MatrixXcd> lu(M);
    if (!lu.isInvertible())
      throw Error("FrequencyResponse: " + std::string(period > 0.0 ? "zI - A" : "sI - A") + " is singular at omega = " +
                  Text(w) + " rad/s (a pole on the " + (period > 0.0 ? "unit circle" : "imaginary axis") + ")");
    data.response.push_back(Cc * lu.solve(Bc) + Dc);
  }
  return data;
}

FrequencyResponseData FrequencyResponse(const Linearization& linearization, const Vector& omega) {
  return FrequencyResponse(linearization.A, linearization.B, linearization.C, linearization.D, omega,
                           linearization.period);
}

}  // namespace blockwork
