#include <blockwork/framework/internal/diagnostics.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/internal/config_checks.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace blockwork::internal {

namespace {
// "element 2 = nan" for the first NaN or infinite entry of `v`, or empty.
std::string FirstNonFiniteElement(ConstVectorMap v) {
  if (v.allFinite()) return {};
  int i = 0;
  while (std::isfinite(v[i])) ++i;
  return "element " + std::to_string(i) + " = " + Num(v[i]);
}
}  // namespace

bool AnyNonFiniteOutput(const Context& root) { return !ContextAccess::all_output_values(root).allFinite(); }

std::string FirstNonFiniteOutput(const System& system, const Context& root) {
  const auto& leaves = system.leaves();
  auto describe = [&](int leaf, int port) -> std::string {
    const std::string element = FirstNonFiniteElement(
        ContextAccess::output_buffer(ContextAccess::leaf_context(root, leaf), OutputPortIndex(port)));
    if (element.empty()) return {};
    const LeafSystem& l = *leaves[leaf];
    return "block '" + l.path_name() + "', output port '" + l.get_output_port(OutputPortIndex(port)).name() + "' " +
           element + " (the first non-finite output in evaluation order)";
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

std::vector<ScannedView> ViewsToScan(const System& system, const Context& root) {
  std::vector<ScannedView> views;
  std::vector<const double*> seen;
  auto add = [&](const Context& leaf_context, const LeafSystem& leaf, int port, const std::string& how) {
    if (!PortAccess::is_view(leaf.get_output_port(OutputPortIndex(port)))) return;  // scanned with the storage
    const ConstVectorMap v = ContextAccess::output_buffer(leaf_context, OutputPortIndex(port));
    if (std::find(seen.begin(), seen.end(), v.data()) != seen.end()) return;
    seen.push_back(v.data());
    views.push_back({v.data(), static_cast<int>(v.size()),
                     how + "output port '" + leaf.get_output_port(OutputPortIndex(port)).name() + "' of block '" +
                         leaf.path_name() + "'"});
  };
  const auto& leaves = system.leaves();
  if (!system.is_diagram()) {
    for (int j = 0; j < system.num_output_ports(); ++j) add(root, *leaves[0], j, "");
    return views;
  }
  const auto& d = static_cast<const Diagram&>(system);
  for (int j = 0; j < d.num_output_ports(); ++j) {
    const DiagramAccess::FlatPort& src = DiagramAccess::flat_exported_output_source(d, OutputPortIndex(j));
    add(ContextAccess::leaf_context(root, src.leaf), *leaves[src.leaf], src.port,
        "exported as '" + d.get_output_port(OutputPortIndex(j)).name() + "': ");
  }
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k) {
    if (leaves[k]->publish_events().empty()) continue;  // only what publishes (loggers) read
    for (int i = 0; i < leaves[k]->num_input_ports(); ++i) {
      const DiagramAccess::FlatPort& src = DiagramAccess::flat_input_source(d, k, i);
      if (src.leaf < 0) continue;  // a fixed input: the user's value
      add(ContextAccess::leaf_context(root, src.leaf), *leaves[src.leaf], src.port,
          "read by '" + leaves[k]->path_name() + "': ");
    }
  }
  return views;
}

std::string FirstNonFiniteView(const std::vector<ScannedView>& views) {
  for (const ScannedView& v : views) {
    const std::string element = FirstNonFiniteElement(ConstVectorMap(v.data, v.size));
    if (!element.empty()) return v.description + " " + element;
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
