// Registry entries of the blocks in blocks/control/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterControlBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
