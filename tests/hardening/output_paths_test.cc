// Output paths that would write where nobody asked: an empty or all-blank
// path (an unset shell variable, a stray quote) is an error of the atomic
// writer, and nothing is created in the working directory.
#include "support/test_folders.h"
#include "support/error_of.h"
#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/types.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace blockwork {
namespace {

using ::testing::HasSubstr;
using test::ErrorOf;

namespace fs = std::filesystem;

// A fresh, empty working directory for the duration of a test.
class InEmptyFolder {
 public:
  InEmptyFolder() {
    folder_ = test::FreshFolder("hardening_output_paths",
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    old_ = fs::current_path();
    fs::current_path(folder_);
  }
  ~InEmptyFolder() {
    std::error_code ec;
    fs::current_path(old_, ec);
    fs::remove_all(folder_, ec);
  }
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(folder_)) names.push_back("'" + e.path().filename().string() + "'");
    return names;
  }

 private:
  fs::path folder_, old_;
};

TEST(OutputPaths, EmptyOrBlankPathIsAnErrorAndWritesNothing) {
  InEmptyFolder here;
  EXPECT_THAT(ErrorOf([] { WriteFileAtomically("", "x\n", "metrics"); }), HasSubstr("metrics: empty path"));
  for (const std::string blank : {" ", "   ", "\t", " \n "}) {
    EXPECT_THAT(ErrorOf([&] { WriteFileAtomically(blank, "x\n", "metrics"); }),
                HasSubstr("metrics: blank path '" + blank + "'"))
        << "path '" << blank << "'";
  }
  EXPECT_TRUE(here.Entries().empty()) << ::testing::PrintToString(here.Entries());
}

TEST(OutputPaths, PathNamingAFolderIsAnErrorAndWritesNothing) {
  InEmptyFolder here;
  fs::create_directories("sub");
  // "sub/" names a folder, not a file: nothing is written inside it.
  EXPECT_THAT(ErrorOf([] { WriteFileAtomically("sub/", "x\n", "metrics"); }),
              HasSubstr("metrics: cannot write 'sub/': the path names a folder, not a file"));
  EXPECT_TRUE(fs::is_empty("sub"));
}

}  // namespace
}  // namespace blockwork
