// The registry of temporaries in progress (framework/atomic_file.h): what a
// program's signal handler calls to leave no temporary file behind, and the
// library's promise to install no signal handler itself.
#include "support/test_folders.h"
#include "support/error_of.h"
#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/types.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Fresh(const std::string& name) { return test::FreshFolder("hardening_pending_temporaries", name); }
std::vector<std::string> Names(const fs::path& dir) { return test::SortedEntries(dir); }

TEST(PendingTemporaries, RemovePendingTemporariesUnlinksWhatIsInProgressOnly) {
  const fs::path dir = Fresh("in_progress");
  WriteFileAtomically((dir / "done.txt").string(), "finished\n");
  PendingTemporary a((dir / "a.svg").string(), "test");
  PendingTemporary b((dir / "b.svg").string(), "test");
  // Unique, hidden names beside the target, created empty.
  EXPECT_THAT(a.path(), HasSubstr("/.a.svg.tmp."));
  EXPECT_TRUE(fs::is_regular_file(a.path()));
  EXPECT_TRUE(fs::is_regular_file(b.path()));
  std::ofstream(b.path()) << "what a child program wrote";
  b.Commit();  // b.svg is in place: no longer a temporary
  RemovePendingTemporaries();
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"b.svg", "done.txt"}));
  // A commit after the removal fails, naming the target.
  EXPECT_THAT(test::ErrorOf([&] { a.Commit(); }),
              HasSubstr("test: cannot write '" + (dir / "a.svg").string() + "': rename from '"));
}

TEST(PendingTemporaries, SlotsAreReusedAndAFullRegistryStillWrites) {
  const fs::path dir = Fresh("full");
  // More pending temporaries than slots: the extra ones are unregistered
  // (RemovePendingTemporaries misses them) but work; the destructors remove
  // every one that was not committed.
  {
    std::vector<std::unique_ptr<PendingTemporary>> pending;
    for (int k = 0; k < kMaxPendingTemporaries + 8; ++k)
      pending.push_back(std::make_unique<PendingTemporary>((dir / ("f" + std::to_string(k))).string(), "test"));
    RemovePendingTemporaries();
    EXPECT_EQ(Names(dir).size(), 8u);  // the unregistered ones
  }
  EXPECT_TRUE(Names(dir).empty());
  // Every slot is free again: a new batch is registered whole.
  {
    std::vector<std::unique_ptr<PendingTemporary>> pending;
    for (int k = 0; k < kMaxPendingTemporaries; ++k)
      pending.push_back(std::make_unique<PendingTemporary>((dir / ("g" + std::to_string(k))).string(), "test"));
    RemovePendingTemporaries();
    EXPECT_TRUE(Names(dir).empty());
  }
  // And writes go on as before.
  for (int k = 0; k < 3 * kMaxPendingTemporaries; ++k) WriteFileAtomically((dir / "x").string(), "x\n");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"x"});
}

TEST(PendingTemporaries, TheLibraryInstallsNoSignalHandler) {
  const fs::path dir = Fresh("no_handler");
  WriteFileAtomically((dir / "x").string(), "x\n");
  { PendingTemporary t((dir / "y").string(), "test"); }
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction now {};
    ASSERT_EQ(::sigaction(sig, nullptr, &now), 0);
    EXPECT_EQ(now.sa_handler, SIG_DFL) << "signal " << sig;
  }
}

}  // namespace
}  // namespace blockwork
