// The switching functions of the sliding-mode laws, one definition for every
// robot block and for the flat model in tests/support/closed_loop_flat.h:
//   sgn(ν) of the friction and of its estimate  (docs/model.md §3, §8)
//   sat(s/φ_J) of the joint torque controller    (docs/model.md §6)
//   sat(x̃_1/ε_o) of the sliding observer         (docs/model.md §7)
//
// Contract (every input, NaN and signed zeros included):
//   Sign(x)        = 1 for x > 0, −1 for x < 0, 0 otherwise (±0 and NaN).
//   Saturate(x, φ) = clamp(x/φ, −1, 1) for φ > 0 (x/φ itself inside the
//                    layer, NaN for NaN), Sign(x) for φ ≤ 0 or NaN; the blocks
//                    accept φ ≥ 0, and φ = 0 is the exact sign.
//   SignFunction(kExact, ν, ε_v) = Sign(ν),  SignFunction(kTanh, ν, ε_v) = tanh(ν/ε_v).
// These exact expressions are part of the contract: the paper's nominal
// trace is reproduced to the bit, so a rewrite (say ν·(1/ε_v)) is a change
// of results, not a refactoring.
#pragma once

#include <algorithm>

namespace blockwork::robot {

/// sgn(ν): the exact sign, or its tanh(ν/ε_v) regularization.
enum class SignMode { kExact, kTanh };
/// \var SignMode::kExact
/// Sign(ν), discontinuous at ν = 0 (StribeckFriction then declares a witness there).
/// \var SignMode::kTanh
/// tanh(ν/ε_v), smooth; ε_v > 0 sets the width (the nominal setting).

/// 1, −1 or 0 (for ±0 and NaN).
inline double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

/// sat(x/φ) = clamp(x/φ, −1, 1) for φ > 0; Sign(x) for φ = 0.
inline double Saturate(double x, double phi) {
  if (phi > 0.0) return std::clamp(x / phi, -1.0, 1.0);
  return Sign(x);
}

/// Sign(ν) in SignMode::kExact, tanh(ν/ε_v) in SignMode::kTanh.
double SignFunction(SignMode mode, double nu, double eps_v);

}  // namespace blockwork::robot
