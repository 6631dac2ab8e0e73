// What the simulator says when a value is NaN or infinite: the block, the
// port or state, the element and its value, found in evaluation order so
// that the first non-finite value is where it was born. Internal.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/system.h>

#include <string>
#include <vector>

namespace blockwork::internal {

/// Whether any computed output of the root context is NaN or infinite: one
/// pass over the contiguous output storage (views are not scanned).
bool AnyNonFiniteOutput(const Context& root);

/// "block 'a/b', output port 'y' element 1 = nan (the first non-finite
/// output in evaluation order)", or empty when every computed output is finite.
std::string FirstNonFiniteOutput(const System& system, const Context& root);

/// A view port (state, cache or parameter view) whose values the finite
/// check scans besides the computed outputs: the root's outputs and what a
/// publishing block (a logger) reads. Views are not in the contiguous output
/// storage, so a NaN in one would otherwise be logged or exported unnoticed.
struct ScannedView {
  const double* data;
  int size;
  std::string description;  // "output port 'x_d' of block 'ref'"
};
/// The views of `root` that the finite check scans (see ScannedView).
std::vector<ScannedView> ViewsToScan(const System& system, const Context& root);
/// Describes the first view with a NaN or infinite entry, or empty.
std::string FirstNonFiniteView(const std::vector<ScannedView>& views);

/// The message for a non-finite time derivative `xdot` at t, with the
/// context at the failing state: the first non-finite output (all outputs
/// are evaluated for it), else the first non-finite derivative's block and
/// state with the state's value.
std::string NonFiniteDerivativeMessage(const System& system, const Context& root, double t, ConstVectorMap xdot);

}  // namespace blockwork::internal
