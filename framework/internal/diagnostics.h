// What the simulator says when a value is NaN or infinite: the block, the
// port or state, the element and its value, found in evaluation order so
// that the first non-finite value is where it was born. Internal.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/system.h>

#include <string>

namespace blockwork::internal {

/// Whether any computed output of the root context is NaN or infinite: one
/// pass over the contiguous output storage (views are not scanned).
bool AnyNonFiniteOutput(const Context& root);

/// "block 'a/b', output port 'y' element 1 = nan (the first non-finite
/// output in evaluation order)", or empty when every computed output is finite.
std::string FirstNonFiniteOutput(const System& system, const Context& root);

/// The message for a non-finite time derivative `xdot` at t, with the
/// context at the failing state: the first non-finite output (all outputs
/// are evaluated for it), else the first non-finite derivative's block and
/// state with the state's value.
std::string NonFiniteDerivativeMessage(const System& system, const Context& root, double t, ConstVectorMap xdot);

}  // namespace blockwork::internal
