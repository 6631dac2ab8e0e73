// Registry entries of the blocks in blocks/sources/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterSourceBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
