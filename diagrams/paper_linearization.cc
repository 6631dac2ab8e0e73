#include <blockwork/diagrams/paper_linearization.h>

#include <blockwork/blocks/robot/derivative_filter.h>
#include <blockwork/framework/leaf_system.h>

#include <algorithm>
#include <cstdio>
#include <map>

namespace blockwork::diagrams {

namespace {

LoopLinearization Linearized(const std::string& variant, const Diagram& diagram, const Context& context,
                             std::vector<std::string> set_steady) {
  LoopLinearization out;
  out.variant = variant;
  out.linearization = Linearize(diagram, context, {}, {});
  EigenPairs pairs = EigenDecomposition(out.linearization.A);
  out.eigenvalues = std::move(pairs.values);
  out.eigenvectors = std::move(pairs.vectors);
  out.set_steady = std::move(set_steady);
  return out;
}

// Each name of `names` with its position.
std::map<std::string, int> IndexOf(const std::vector<std::string>& names) {
  std::map<std::string, int> index;
  for (int k = 0; k < static_cast<int>(names.size()); ++k) index[names[static_cast<std::size_t>(k)]] = k;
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

  const auto xc = IndexOf(ContinuousStateNames(*nominal.diagram));
  const auto xd = IndexOf(DiscreteStateNames(*nominal.diagram));
  for (const std::string& name : variants) {
    options.variant = name;
    ClosedLoop loop = BuildClosedLoop(options);
    auto context = loop.diagram->CreateDefaultContext();
    context->SetTime(at.time());
    std::vector<std::string> missing;
    std::vector<const robot::DerivativeFilter*> filters;
    const std::vector<std::string> continuous = ContinuousStateNames(*loop.diagram);
    const std::vector<std::string> discrete = DiscreteStateNames(*loop.diagram);
    int k = 0;
    for (const LeafSystem* leaf : loop.diagram->leaves()) {
      for (int i = 0; i < leaf->num_continuous_states(); ++i, ++k) {
        const std::string& state = continuous[static_cast<std::size_t>(k)];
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
    }
    for (std::size_t kd = 0; kd < discrete.size(); ++kd) {
      auto it = xd.find(discrete[kd]);
      if (it == xd.end())
        throw Error("LinearizePaperLoop: variant '" + name + "': discrete state '" + discrete[kd] +
                    "' is not in the nominal loop");
      context->get_mutable_discrete_state()[static_cast<Eigen::Index>(kd)] = at.discrete_state()[it->second];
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
