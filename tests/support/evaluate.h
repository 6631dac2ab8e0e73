// Value-returning shorthands for unit tests, over the public Calc... API
// (which computes into the caller's storage).
#pragma once

#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/system.h>

namespace blockwork::test {

/// The time derivatives of `system` in `context` (System::CalcTimeDerivatives).
inline Vector Derivatives(const System& system, const Context& context) {
  Vector xdot(system.num_continuous_states());
  system.CalcTimeDerivatives(context, xdot);
  return xdot;
}

/// The discrete state after all of `leaf`'s periodic updates (LeafSystem::CalcDiscreteUpdate).
inline Vector DiscreteUpdate(const LeafSystem& leaf, const Context& context) {
  Vector next(leaf.num_discrete_states());
  leaf.CalcDiscreteUpdate(context, next);
  return next;
}

}  // namespace blockwork::test
