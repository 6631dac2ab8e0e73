#include "check_listing.h"

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/io/numbers.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

namespace blockwork::tools {

namespace {

// "plant/x" -> "integrator" (nested diagrams: "diagram"), from the description.
void CollectTypes(const io::DiagramDescription& d, const std::string& prefix, std::vector<std::string>& order,
                  std::map<std::string, std::string>& types) {
  for (const io::BlockDescription& b : d.blocks) {
    const std::string path = prefix + b.name;
    order.push_back(path);
    if (b.is_diagram()) {
      types[path] = b.include.empty() ? "diagram" : "diagram (include: " + b.include + ")";
      CollectTypes(*b.diagram, path + "/", order, types);
    } else {
      types[path] = b.type;
    }
  }
}

// A system's path relative to the root ("plant/x"); "" for the root.
std::string Relative(const System& system, const System& root) {
  const std::string full = system.path_name(), prefix = root.path_name() + "/";
  return full.rfind(prefix, 0) == 0 ? full.substr(prefix.size()) : (&system == &root ? "" : full);
}

std::string Plural(long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void Ports(const System& s, const std::string& path, std::ostream& out, std::ostream& feedthrough, bool& any) {
  for (int i = 0; i < s.num_input_ports(); ++i) {
    const InputPort& u = s.get_input_port(InputPortIndex(i));
    out << "  " << path << "." << u.name() << ": input, size " << u.size() << "\n";
  }
  for (int i = 0; i < s.num_output_ports(); ++i) {
    const OutputPort& y = s.get_output_port(OutputPortIndex(i));
    out << "  " << path << "." << y.name() << ": output, size " << y.size() << "\n";
    if (y.feedthrough().empty()) continue;
    any = true;
    feedthrough << "  " << path << "." << y.name() << " <-";
    for (InputPortIndex u : y.feedthrough()) feedthrough << " " << path << "." << s.get_input_port(u).name();
    feedthrough << "\n";
  }
}

}  // namespace

std::string CheckListing(const io::DiagramFile& file, const io::PreparedRun& run) {
  const Diagram& root = run.diagram();
  std::vector<const System*> loggers;
  for (const io::LoggedPort& p : run.built().logged) loggers.push_back(p.logger);
  std::vector<const LeafSystem*> leaves;
  for (const LeafSystem* leaf : root.leaves())
    if (std::find(loggers.begin(), loggers.end(), leaf) == loggers.end()) leaves.push_back(leaf);

  std::vector<std::string> order;
  std::map<std::string, std::string> types;
  CollectTypes(file.diagram, "", order, types);
  long nx = 0, nxd = 0;
  for (const LeafSystem* leaf : leaves) nx += leaf->num_continuous_states(), nxd += leaf->num_discrete_states();

  std::ostringstream s, ports, feedthrough;
  s << "diagram '" << root.name() << "': " << Plural(static_cast<long>(leaves.size()), "block", "blocks") << ", "
    << Plural(nx, "continuous state", "continuous states") << ", "
    << Plural(nxd, "discrete state", "discrete states") << ", end time "
    << (file.simulation.t_final ? io::FormatNumber(*file.simulation.t_final) + " s" : std::string("not given"))
    << "\nblocks:\n";
  for (const std::string& path : order) s << "  " << path << ": " << types[path] << "\n";
  s << "continuous states:\n";
  for (const LeafSystem* leaf : leaves)
    for (int i = 0; i < leaf->num_continuous_states(); ++i)
      s << "  " << Relative(*leaf, root) << "." << leaf->continuous_state_name(i) << "\n";
  if (nx == 0) s << "  (none)\n";
  s << "discrete states:\n";
  for (const LeafSystem* leaf : leaves)
    if (leaf->num_discrete_states() > 0)
      s << "  " << Relative(*leaf, root) << ": " << Plural(leaf->num_discrete_states(), "entry", "entries") << "\n";
  if (nxd == 0) s << "  (none)\n";
  bool any = false;
  Ports(root, "", ports, feedthrough, any);
  for (const LeafSystem* leaf : leaves) Ports(*leaf, Relative(*leaf, root), ports, feedthrough, any);
  s << "ports:\n" << ports.str();
  s << "direct feedthrough (an output <- the inputs it reads in the same evaluation):\n"
    << (any ? feedthrough.str() : std::string("  (none)\n"));
  return s.str();
}

}  // namespace blockwork::tools
