// What a diagram or builder lists, as text tests can compare:
// "a.y -> k.u0" for a connection, "k.u0" for a port.
#pragma once

#include <blockwork/framework/diagram.h>

#include <string>
#include <vector>

namespace blockwork::test {

/// "from.port -> to.port" for each connection, in order.
inline std::vector<std::string> Names(const std::vector<Diagram::Connection>& connections) {
  std::vector<std::string> out;
  for (const auto& c : connections) out.push_back(c.from->qualified_name() + " -> " + c.to->qualified_name());
  return out;
}

/// "system.port" for each input port, in order.
inline std::vector<std::string> Names(const std::vector<const InputPort*>& ports) {
  std::vector<std::string> out;
  for (const InputPort* p : ports) out.push_back(p->qualified_name());
  return out;
}

}  // namespace blockwork::test
