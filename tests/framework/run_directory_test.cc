// framework/run_directory.h with a layout of its own (the paper's is tested
// in tests/hardening): the run id, SHA-256, the marker and its status, the
// check, the clearing, CreateFolders and JsonString.
#include "support/test_folders.h"

#include <blockwork/framework/run_directory.h>
#include <blockwork/framework/types.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

fs::path Fresh(const std::string& name) { return test::FreshFolder("framework_run_directory", name); }

void Put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A program that writes out.csv and metrics.json, and figures/*.png.
RunDirectoryLayout Layout() {
  RunDirectoryLayout l;
  l.files = {"out.csv", "metrics.json"};
  l.is_figure = [](const std::string& name) { return fs::path(name).extension() == ".png"; };
  return l;
}

TEST(RunDirectory, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Every padding case around the 56- and 64-byte boundaries is consistent
  // (a different input, a different digest).
  std::set<std::string> seen;
  for (int n = 50; n < 140; ++n) seen.insert(Sha256Hex(std::string(n, 'x')));
  EXPECT_EQ(seen.size(), 90u);
}

TEST(RunDirectory, RunIdsAreUniqueAndNameTimeAndProcess) {
  const std::string a = NewRunId(), b = NewRunId();
  EXPECT_NE(a, b);
  // <yyyymmdd>T<hhmmss>Z-<pid>-<8 hex digits>
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(a.size(), 16 + 1 + pid.size() + 1 + 8) << a;
  for (size_t i : {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14}) EXPECT_TRUE(std::isdigit(a[i])) << a;
  EXPECT_EQ(a.substr(8, 1) + a.substr(15, 2), "TZ-") << a;
  EXPECT_EQ(a.substr(17, pid.size() + 1), pid + "-") << a;
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef", 18 + pid.size()), std::string::npos) << a;
}

TEST(RunDirectory, TheMarkerCarriesTheStatusAndTheCheckUsesTheLayout) {
  const fs::path dir = Fresh("layout");
  Put(dir / "out.csv", "t\n0\n");
  Put(dir / "metrics.json", "{\n  \"run_id\": \"r1\"\n}\n");
  Put(dir / "figures" / "x.png", "PNG");
  WriteRunMarker(dir.string(), "r1", "prog", {"out.csv", "metrics.json", "figures/x.png"}, "failed");
  const std::string marker = test::ReadFileText(dir / kRunMarker);
  EXPECT_THAT(marker, StartsWith("{\n  \"run_id\": \"r1\",\n  \"program\": \"prog\",\n  \"status\": \"failed\",\n"));
  EXPECT_THAT(marker, HasSubstr("{\"path\": \"out.csv\", \"size\": 4, \"sha256\": \"" + Sha256Hex("t\n0\n") + "\"}"));
  EXPECT_EQ(CheckRunDirectory(dir.string(), Layout()), "");
  // Without a status the key is left out.
  WriteRunMarker(dir.string(), "r1", "prog", {"out.csv"});
  EXPECT_THAT(test::ReadFileText(dir / kRunMarker), ::testing::Not(HasSubstr("status")));
  // The layout's files and figures must be listed; other files need not be.
  EXPECT_THAT(CheckRunDirectory(dir.string(), Layout()), HasSubstr("'metrics.json' is not listed"));
  WriteRunMarker(dir.string(), "r1", "prog", {"out.csv", "metrics.json"});
  EXPECT_THAT(CheckRunDirectory(dir.string(), Layout()), HasSubstr("'figures/x.png' is not listed"));
  EXPECT_EQ(CheckRunDirectory(dir.string(), RunDirectoryLayout{{}, {"out.csv", "metrics.json"}, nullptr, {}}), "");
  // A status that would need escaping is refused (the marker is read back as written).
  EXPECT_THROW(WriteRunMarker(dir.string(), "r1", "prog", {}, "a\"b"), Error);
}

TEST(RunDirectory, ClearingRemovesTheLayoutsFilesAndEmptiedFolders) {
  const fs::path dir = Fresh("clear");
  RunDirectoryLayout l = Layout();
  l.folders = {"case_a"};
  l.old_temporaries = {"out.csv.tmp"};
  for (const char* f : {"out.csv", "metrics.json", "figures/y.png", "case_a/out.csv", "case_a/figures/z.png",
                        "out.csv.tmp", ".out.csv.tmp.999999999.1", "listed_by_the_marker.txt"})
    Put(dir / f, "old");
  WriteRunMarker(dir.string(), "old", "prog", {"listed_by_the_marker.txt"});
  Put(dir / "notes.txt", "mine");
  Put(dir / "figures" / "keep.jpg", "mine");
  ClearRunDirectory(dir.string(), l);
  EXPECT_EQ(test::SortedEntries(dir, true), (std::vector<std::string>{"figures", "figures/keep.jpg", "notes.txt"}));
}

TEST(RunDirectory, CreateFoldersMakesParentsAndNamesWhatFails) {
  const fs::path dir = Fresh("folders");
  CreateFolders((dir / "a" / "b" / "c").string());
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b" / "c"));
  CreateFolders((dir / "a" / "b").string());  // existing: fine
  Put(dir / "file", "x");
  try {
    CreateFolders((dir / "file" / "sub").string());
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot create folder '" + (dir / "file" / "sub").string() + "'"));
  }
  EXPECT_THROW(CreateFolders((dir / "file").string()), Error);  // exists, not a folder
}

TEST(RunDirectory, JsonStringEscapesWhatJsonNeeds) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonString("line\nnext\ttab\x01"), "\"line\\nnext\\ttab\\u0001\"");
  EXPECT_EQ(JsonString("μ̂ block 'x'"), "\"μ̂ block 'x'\"");
}

}  // namespace
}  // namespace blockwork
