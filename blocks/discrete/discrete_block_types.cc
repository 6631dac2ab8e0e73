// Registry entries of the blocks in blocks/discrete/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterDiscreteBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
