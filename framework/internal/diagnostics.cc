#include <blockwork/framework/internal/diagnostics.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/internal/config_checks.h>

#include <cmath>
#include <sstream>

namespace blockwork::internal {

bool AnyNonFiniteOutput(const Context& root) { return !ContextAccess::all_output_values(root).allFinite(); }

std::string FirstNonFiniteOutput(const System& system, const Context& root) {
  const auto& leaves = system.leaves();
  auto describe = [&](int leaf, int port) -> std::string {
    ConstVectorMap v = ContextAccess::output_buffer(ContextAccess::leaf_context(root, leaf), OutputPortIndex(port));
    if (v.allFinite()) return {};
    int i = 0;
    while (std::isfinite(v[i])) ++i;
    const LeafSystem& l = *leaves[leaf];
    return "block '" + l.path_name() + "', output port '" + l.get_output_port(OutputPortIndex(port)).name() +
           "' element " + std::to_string(i) + " = " + Num(v[i]) + " (the first non-finite output in evaluation order)";
  };
  if (system.is_diagram()) {
    for (const DiagramAccess::FlatPort& p : DiagramAccess::schedule(static_cast<const Diagram&>(system))) {
      std::string text = describe(p.leaf, p.port);
      if (!text.empty()) return text;
    }
  } else {
    for (int p = 0; p < system.num_output_ports(); ++p) {
      std::string text = describe(0, p);
      if (!text.empty()) return text;
    }
  }
  return {};
}

std::string NonFiniteDerivativeMessage(const System& system, const Context& root, double t, ConstVectorMap xdot) {
  std::ostringstream os;
  os.precision(12);
  os << "Simulator: non-finite time derivative at t = " << t << ": ";
  // The derivative evaluation may not have computed every output.
  bool outputs_ok = true;
  try {
    SystemAccess::CalcAllOutputs(system, root);
  } catch (...) {
    outputs_ok = false;
  }
  if (outputs_ok) {
    const std::string output = FirstNonFiniteOutput(system, root);
    if (!output.empty()) return os.str() + output;
  }
  const auto& leaves = system.leaves();
  const Diagram* diagram = system.is_diagram() ? static_cast<const Diagram*>(&system) : nullptr;
  auto offset = [&](int k) { return diagram ? DiagramAccess::continuous_state_offset(*diagram, k) : 0; };
  const ConstVectorMap x = root.continuous_state();
  for (int i = 0; i < xdot.size(); ++i) {
    if (std::isfinite(xdot[i])) continue;
    int k = 0;
    for (int j = 0; j < static_cast<int>(leaves.size()); ++j)
      if (leaves[j]->num_continuous_states() > 0 && offset(j) <= i) k = j;
    const LeafSystem& l = *leaves[k];
    os << "block '" << l.path_name() << "', derivative of continuous state '"
       << l.continuous_state_name(i - offset(k)) << "' = " << Num(xdot[i]) << " (state value " << Num(x[i])
       << (outputs_ok ? "; all outputs are finite)" : ")");
    return os.str();
  }
  os << "(culprit not found)";
  return os.str();
}

}  // namespace blockwork::internal
