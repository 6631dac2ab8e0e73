// RunOnDeepStack: runs a function on a thread with a large stack and waits
// for it, rethrowing what it threw. The loader and the builder recurse once
// per nesting level (includes, inline diagrams), and a file may nest up to
// the framework's limit (limits::kMaxDiagramDepth levels): that limit, not
// the caller's thread stack (8 MiB on the main thread, less on others, and
// sanitizers multiply frame sizes), must bound what loads. Internal to io/.
#pragma once

#include <functional>

namespace blockwork::io::internal {

/// Bytes of the stack RunOnDeepStack gives (reserved address space; only
/// what the recursion touches is committed).
inline constexpr long kDeepStackBytes = 512L << 20;

/// Nesting up to which the loader and the builder run on the caller's own
/// stack: files in a base/include chain, or diagrams inside diagrams. Past
/// it they run on the deep stack (a loader that finds itself deeper starts
/// again there). Handing the work to another thread costs about 0.3 ms for
/// the paper's file (1.13 ms in place, 1.44 ms across threads), more in
/// memory allocated on one thread and used and freed on the other than in
/// the thread itself.
inline constexpr int kInPlaceNesting = 16;

/// Thrown by work run in place (on the caller's stack) that finds its input
/// nests deeper than kInPlaceNesting: run it again with RunOnDeepStack.
struct NeedsDeepStack {};

/// Runs `work` on a new thread with a kDeepStackBytes stack and returns
/// when it ends; an exception it throws is rethrown here. If the thread
/// cannot be made, runs `work` on the calling thread.
void RunOnDeepStack(const std::function<void()>& work);

}  // namespace blockwork::io::internal
