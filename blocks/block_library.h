// The block library's registry entries, one function per group folder of
// blocks/ (linear/, control/, discrete/, nonlinear/, sources/, lookup/).
// BlockRegistry::WithPrimitiveBlocks calls RegisterLibraryBlocks, so every
// library block is constructible by name like the primitives.
#pragma once

#include <blockwork/blocks/block_registry.h>

namespace blockwork::internal {

/// Every group below, in this order.
void RegisterLibraryBlocks(BlockRegistry& registry);

void RegisterLinearBlocks(BlockRegistry& registry);     ///< blocks/linear/
void RegisterControlBlocks(BlockRegistry& registry);    ///< blocks/control/
void RegisterDiscreteBlocks(BlockRegistry& registry);   ///< blocks/discrete/
void RegisterNonlinearBlocks(BlockRegistry& registry);  ///< blocks/nonlinear/
void RegisterSourceBlocks(BlockRegistry& registry);     ///< blocks/sources/
void RegisterLookupBlocks(BlockRegistry& registry);     ///< blocks/lookup/

}  // namespace blockwork::internal
