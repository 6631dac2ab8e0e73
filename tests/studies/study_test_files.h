// Small diagram and study files for the studies tests, written into a
// scratch folder: closed-form runs, so that a case's metrics are known.
#pragma once

#include "support/test_folders.h"

#include <filesystem>
#include <fstream>
#include <string>

namespace blockwork::studies::test {

/// x' = k x, x(0) = x0 (an integrator fed back through a gain), so
/// x(t) = x0 e^{k t}; and a first-order lag of a constant c with time
/// constant tau from rest, y(t) = c (1 - e^{-t/tau}). Logged every 0.1 s;
/// the metrics read x and the lag, not the constant (which is logged too).
inline std::string ExponentialDiagram(const std::string& simulation = "{t_final: 1, rtol: 1e-10, atol: 1e-12, state_limit: 1e6}") {
  return R"(blockwork: 1
name: exponential
blocks:
  - {name: x, type: integrator, parameters: {initial_value: 1}}
  - {name: k, type: gain, parameters: {k: 1}}
  - {name: c, type: constant, parameters: {value: [2, 3]}}
  - {name: lag, type: first_order_lag, parameters: {tau: 0.5, size: 2}}
connections:
  - "x.y -> k.u"
  - "k.y -> x.u"
  - "c.y -> lag.u"
simulation: )" + simulation + R"(
log: {period: 0.1, ports: [c.y, x.y, lag.y]}
metrics:
  - {name: x_end, kind: final, of: x.y}
  - {name: lag_end, kind: final, of: lag.y, components: each}
)";
}

/// Writes `text` to dir/name and returns the path.
inline std::string WriteFile(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace blockwork::studies::test
