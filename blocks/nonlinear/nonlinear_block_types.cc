// Registry entries of the blocks in blocks/nonlinear/.
#include <blockwork/blocks/block_library.h>

namespace blockwork::internal {

void RegisterNonlinearBlocks(BlockRegistry& /*registry*/) {}

}  // namespace blockwork::internal
