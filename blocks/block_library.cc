#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterLibraryBlocks(BlockRegistry& registry) {
  RegisterLinearBlocks(registry);
  RegisterControlBlocks(registry);
  RegisterDiscreteBlocks(registry);
  RegisterNonlinearBlocks(registry);
  RegisterSourceBlocks(registry);
  RegisterLookupBlocks(registry);
}

}  // namespace blockwork::internal
