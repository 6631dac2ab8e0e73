// The simulator's checks of its configuration, and the number format of
// its messages. Internal.
#pragma once

#include <blockwork/framework/simulator_config.h>
#include <blockwork/framework/system.h>

#include <string>

namespace blockwork::internal {

/// A number for messages: `precision` significant digits, "nan" for any NaN
/// (its sign means nothing).
std::string Num(double v, int precision = 12);

/// Throws a blockwork::Error naming the first invalid field of `config`
/// ("SimulatorConfig.rtol = -1 is invalid: must be finite and >= 0") for a
/// system with `nx` continuous states.
void ValidateSimulatorConfig(const SimulatorConfig& config, int nx);

/// The absolute tolerance of each continuous state of `system`: atol, then
/// atol_per_state, then each atol_by_system entry in order. Throws for an
/// unknown path, a system without continuous state or a bad value.
Vector ResolveAbsoluteTolerances(const SimulatorConfig& config, const System& system);

}  // namespace blockwork::internal
