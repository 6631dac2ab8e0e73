// The framework's size, depth and name limits, checked before anything is
// allocated: a bad or absurd size is a named blockwork::Error, never an
// allocation of gigabytes or an Eigen assertion (docs/hardening.md, "Limits
// and rules"). The memory they allow stays far below 2 GiB per context and
// simulator.
#pragma once

#include <string>

namespace blockwork {

/// The limits; every one is checked where the quantity is declared.
namespace limits {

/// Entries of one port, one continuous or discrete state, one parameter.
inline constexpr int kMaxVectorSize = 1 << 20;
/// Input ports, or output ports, of one system.
inline constexpr int kMaxPorts = 4096;
/// Doubles of one context: every state, parameter and computed output of
/// every leaf, summed in 64 bits (32 MiB).
inline constexpr long long kMaxContextEntries = 1LL << 22;
/// Witness functions (zero-crossing guards) of one system: a leaf's own
/// (DeclareWitnessFunction), or a diagram's summed over its leaves. Each one
/// costs a few hundred bytes in its block and an evaluation at every step,
/// so a size that gives a witness per entry (a saturation of 2^20 entries)
/// is refused here rather than taking gigabytes and seconds to make.
inline constexpr int kMaxWitnesses = 1 << 16;
/// Levels of diagrams nested in one another (a leaf in the root is level 1).
inline constexpr int kMaxDiagramDepth = 1000;
/// Bytes of a system, port or export name.
inline constexpr int kMaxNameLength = 255;

}  // namespace limits

/// Throws a blockwork::Error if `name` breaks the one name rule of
/// systems, ports and exports: 1 to limits::kMaxNameLength bytes of valid
/// UTF-8, with no control character, whitespace, quote (' " `) or any of
/// the characters the path grammar reserves (/ . [ ] ,) and no "->".
/// `what` starts the message ("DeclareInputPort: input port").
void CheckName(const std::string& name, const std::string& what);

/// Throws if `size` is not in 1..limits::kMaxVectorSize; `what` names the
/// vector ("DeclareInputPort: input port 'u' of system 'k'").
void CheckVectorSize(long long size, const std::string& what);

}  // namespace blockwork
