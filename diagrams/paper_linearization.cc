#include <blockwork/diagrams/paper_linearization.h>

#include <blockwork/blocks/robot/derivative_filter.h>
#include <blockwork/framework/leaf_system.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
#include <map>

namespace blockwork::diagrams {

namespace {

// Sorts eigenpairs by decreasing real part, then decreasing imaginary part.
void SortedEigen(const Matrix& A, Eigen::VectorXcd* values, Eigen::MatrixXcd* vectors) {
  Eigen::EigenSolver<Matrix> solver(A, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success) throw Error("LinearizePaperLoop: the eigenvalue iteration did not converge");
  const Eigen::VectorXcd v = solver.eigenvalues();
  const Eigen::MatrixXcd V = solver.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return v[a].real() != v[b].real() ? v[a].real() > v[b].real() : v[a].imag() > v[b].imag();
  });
  values->resize(v.size());
  vectors->resize(V.rows(), V.cols());
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    (*values)[k] = v[order[static_cast<std::size_t>(k)]];
    vectors->col(k) = V.col(order[static_cast<std::size_t>(k)]);
  }
}

LoopLinearization Linearized(const std::string& variant, const Diagram& diagram, const Context& context,
                             std::vector<std::string> set_steady) {
  LoopLinearization out;
  out.variant = variant;
  out.linearization = Linearize(diagram, context, {}, {});
  SortedEigen(out.linearization.A, &out.eigenvalues, &out.eigenvectors);
  out.set_steady = std::move(set_steady);
  return out;
}

// "<path>.<state>" of every continuous (or discrete) state entry, with its index.
std::map<std::string, int> StateIndex(const System& system, bool discrete) {
  std::map<std::string, int> index;
  int k = 0;
  for (const LeafSystem* leaf : system.leaves()) {
    const int size = discrete ? leaf->num_discrete_states() : leaf->num_continuous_states();
    for (int i = 0; i < size; ++i, ++k)
      index[leaf->path_name() + "." + (discrete ? "xd" + std::to_string(i) : leaf->continuous_state_name(i))] = k;
  }
  return index;
}

}  // namespace

std::vector<LoopLinearization> LinearizePaperLoop(double time, const std::vector<std::string>& variants,
                                                  ClosedLoopOptions options) {
  options.log = false;
  options.variant = "nominal";
  ClosedLoop nominal = BuildClosedLoop(options);
  Simulator sim(*nominal.diagram, options.simulator);
  const SimulationResult result = sim.AdvanceTo(time);
  if (result.stopped_early)
    throw Error("LinearizePaperLoop: the nominal run stopped at t = " + std::to_string(result.t_final) + ": " +
                result.stop_reason);
  const Context& at = sim.get_context();
  std::vector<LoopLinearization> out;
  out.push_back(Linearized("nominal", *nominal.diagram, at, {}));

  const auto xc = StateIndex(*nominal.diagram, false), xd = StateIndex(*nominal.diagram, true);
  for (const std::string& name : variants) {
    options.variant = name;
    ClosedLoop loop = BuildClosedLoop(options);
    auto context = loop.diagram->CreateDefaultContext();
    context->SetTime(at.time());
    std::vector<std::string> missing;
    std::vector<const robot::DerivativeFilter*> filters;
    int k = 0, kd = 0;
    for (const LeafSystem* leaf : loop.diagram->leaves()) {
      for (int i = 0; i < leaf->num_continuous_states(); ++i, ++k) {
        const std::string state = leaf->path_name() + "." + leaf->continuous_state_name(i);
        if (auto it = xc.find(state); it != xc.end()) {
          context->get_mutable_continuous_state()[k] = at.continuous_state()[it->second];
          continue;
        }
        const auto* filter = dynamic_cast<const robot::DerivativeFilter*>(leaf);
        if (filter == nullptr)
          throw Error("LinearizePaperLoop: variant '" + name + "': state '" + state +
                      "' is not in the nominal loop and has no steady-value rule");
        if (filters.empty() || filters.back() != filter) filters.push_back(filter);
        missing.push_back(state);
      }
      for (int i = 0; i < leaf->num_discrete_states(); ++i, ++kd) {
        const std::string state = leaf->path_name() + ".xd" + std::to_string(i);
        auto it = xd.find(state);
        if (it == xd.end())
          throw Error("LinearizePaperLoop: variant '" + name + "': discrete state '" + state +
                      "' is not in the nominal loop");
        context->get_mutable_discrete_state()[kd] = at.discrete_state()[it->second];
      }
    }
    // A filter at rest on its input: z1 = u, z2 = 0 (its input, the measured
    // torque, does not depend on the filter's own state).
    for (const robot::DerivativeFilter* filter : filters) {
      Context& fc = context->GetMutableSubsystemContext(*filter);
      const Vector u = filter->get_input_port("u").Eval(fc);
      VectorMap z = fc.get_mutable_continuous_state();
      z.head(u.size()) = u;
      z.tail(z.size() - u.size()).setZero();
    }
    out.push_back(Linearized(name, *loop.diagram, *context, missing));
  }
  return out;
}

std::vector<std::string> DominantStates(const LoopLinearization& loop, int k, double threshold) {
  const Eigen::VectorXd magnitude = loop.eigenvectors.col(k).cwiseAbs();
  const double largest = magnitude.maxCoeff();
  std::vector<std::pair<double, std::string>> entries;
  for (Eigen::Index i = 0; i < magnitude.size(); ++i) {
    const double r = largest > 0.0 ? magnitude[i] / largest : 0.0;
    if (r >= threshold) entries.push_back({r, loop.linearization.state_names[static_cast<std::size_t>(i)]});
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (const auto& [r, name] : entries) {
    char text[32];
    std::snprintf(text, sizeof text, " (%.2f)", r);
    out.push_back(name + text);
  }
  return out;
}

}  // namespace blockwork::diagrams
