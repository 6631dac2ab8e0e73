// Registry entries of the blocks in blocks/lookup/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterLookupBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
