// WriteFileAtomically: a file that is written whole or not at all.
//
// The text goes to a temporary file in the target's folder, created with a
// name no other writer uses (process id, a random number, O_EXCL), and is
// then renamed over the target. Readers never see a partial file, and the
// processes of a parameter sweep writing into one folder never share a
// temporary. On failure the temporary is removed and a blockwork::Error
// says "<who>: cannot write '<path>': <what failed> (<system reason>)".
// An empty or all-blank path, or one that names a folder ("out/"), is an
// error before anything is written.
//
// Interruption. While a temporary file is being written its path is in a
// fixed-size, lock-free registry, and RemovePendingTemporaries() unlinks
// every registered one using nothing but atomic loads and unlink(2), so a
// program's SIGINT/SIGTERM handler may call it. The library installs no
// signal handler and changes no signal mask: that is the program's choice
// (examples/paper_reproduction installs one that removes the temporaries
// and exits with 128 + the signal; docs/hardening.md, "Run directories").
#pragma once

#include <string>

namespace blockwork {

/// Writes `text` to `path` whole or not at all (see the file comment); errors
/// start with `who`.
void WriteFileAtomically(const std::string& path, const std::string& text,
                         const std::string& who = "WriteFileAtomically");

/// Unlinks every temporary file that is being written right now (by
/// WriteFileAtomically, or registered with PendingTemporary), in any thread.
/// Async-signal-safe: made for a signal handler that then ends the process
/// (the writers are not told; a write that goes on after this fails or
/// renames nothing). At most kMaxPendingTemporaries are registered at once
/// and each path must be shorter than kMaxPendingTemporaryPath bytes; a
/// write beyond either limit still happens, unregistered.
void RemovePendingTemporaries() noexcept;

/// Temporaries RemovePendingTemporaries can know of at once.
constexpr int kMaxPendingTemporaries = 64;
/// Bytes of a temporary's path that it can know of (the terminator included).
constexpr int kMaxPendingTemporaryPath = 4096;

/// A temporary file made beside `target` for someone else to fill (a child
/// program's output, e.g. `dot -o`): the constructor creates it empty, with a
/// unique name (".<name>.tmp.<pid>.<random>", O_EXCL) and registers it for
/// RemovePendingTemporaries; Commit() renames it over the target; the
/// destructor removes it unless committed. Throws blockwork::Error (naming
/// `who`, the target and the reason) when it cannot be created or renamed.
class PendingTemporary {
 public:
  /// Creates the empty temporary for `target`; `who` names the caller in errors.
  PendingTemporary(const std::string& target, const std::string& who);
  /// Unregisters it; removes the file unless committed.
  ~PendingTemporary();
  PendingTemporary(const PendingTemporary&) = delete;
  PendingTemporary& operator=(const PendingTemporary&) = delete;

  /// The temporary's path, for the program that fills it.
  const std::string& path() const { return path_; }
  /// Renames the temporary over the target (once; later calls do nothing).
  void Commit();

 private:
  std::string target_, who_, path_;
  int slot_{-1};
  unsigned generation_{0};
  bool committed_{false};
};

}  // namespace blockwork
