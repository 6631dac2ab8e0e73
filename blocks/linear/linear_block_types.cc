// Registry entries of the blocks in blocks/linear/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterLinearBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
