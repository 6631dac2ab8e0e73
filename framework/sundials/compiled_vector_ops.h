// Compiled replacements for the operations of SUNDIALS' serial N_Vector, used
// by the Simulator on the integrator's state vector (CVODE BDF/Adams, ARKODE).
//
// Why: Debian's libsundials_nvecserial is built without optimization, and
// its serial vector operations were a large share of a BDF run's
// instructions (docs/performance.md, "What made the difference"); the same
// loops compiled here with the project's flags cost a fraction of that.
//
// Bit-identical by construction: every operation repeats the stock serial
// module's arithmetic exactly (the same special cases in linearsum and scale,
// chosen on the same conditions, e.g. z == x or a == -b; the same expression
// per element; every reduction a sequential loop in index order, never
// reassociated; floating-point contraction into FMA switched off in the .cc).
// The fused and vector-array operations reproduce what the generic N_V*
// wrappers (sundials_nvector.c) do for a default serial vector, whose fused and
// array operations are disabled (NULL): the same sequence of standard
// operations (e.g. N_VLinearCombination = scale, then linearsum(c[i], X[i],
// 1, z, z) for i >= 1), NOT the serial module's own fused kernels, which round
// differently. Step counts and every figure of the docs are therefore
// unchanged; tests/simulator/compiled_vector_ops_test.cc checks each generic
// function against a stock vector with memcmp. No operation touches the heap.
//
// Vectors keep their stock clone/destroy/space/array-pointer operations; clones
// (N_VClone, N_VCloneVectorArray) copy the ops table, so the integrator's
// internal vectors, all cloned from the vector passed at initialization, get
// these operations too.
#pragma once

#include <sundials/sundials_nvector.h>

namespace blockwork {

/// Replaces the arithmetic operations of the serial N_Vector `v` (standard,
/// local-reduction, fused and vector-array ops) with the compiled ones
/// described above; vectors cloned from `v` afterwards inherit them. Apply it
/// to the state vector before it is handed to CVodeInit / ARKStepCreate (or to
/// any solver that clones it). Idempotent. Throws blockwork::Error if `v` is
/// null or not a serial vector (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL).
void UseCompiledVectorOps(N_Vector v);

/// True if `v` carries the operations installed by UseCompiledVectorOps (for
/// tests and assertions).
bool HasCompiledVectorOps(N_Vector v);

}  // namespace blockwork
