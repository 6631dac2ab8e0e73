// The MPI runner's pieces that need no launcher: which environment counts
// as started by one, and the queue's messages as bytes and back.
#include <blockwork/studies/mpi/mpi_messages.h>
#include <blockwork/studies/mpi/mpi_study.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace blockwork::studies::mpi {
namespace {

using ::testing::HasSubstr;

const char* const kLauncherVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"};

TEST(StartedByMpiLauncher, IsTrueForEachLaunchersVariableAndFalseWithoutThem) {
  for (const char* v : kLauncherVariables) ::unsetenv(v);
  EXPECT_FALSE(StartedByMpiLauncher());
  for (const char* v : kLauncherVariables) {
    ::setenv(v, "0", 1);
    EXPECT_TRUE(StartedByMpiLauncher()) << v;
    ::unsetenv(v);
  }
  ::setenv("SLURM_PROCID", "0", 1);  // an sbatch script's plain run is not launched by MPI
  EXPECT_FALSE(StartedByMpiLauncher());
  ::unsetenv("SLURM_PROCID");
}

TEST(MpiMessages, AReportComesBackWholeAndATornOneIsRefused) {
  internal::Report report;
  report.want = 4;
  report.finished.push_back({CaseRecord{11, CaseStatus::kTooSlow, "11,0.5,too_slow,\"a, b\"", "11,1,0,0.25,1.5"}, 1.75});
  report.finished.push_back({CaseRecord{3, CaseStatus::kCompleted, "", "3,2,1,0,0"}, 0.0});
  const std::string bytes = internal::EncodeReport(report);
  const internal::Report back = internal::DecodeReport(bytes, 2);
  EXPECT_EQ(back.want, 4);
  ASSERT_EQ(back.finished.size(), 2u);
  EXPECT_EQ(back.finished[0].record.id, 11);
  EXPECT_EQ(back.finished[0].record.status, CaseStatus::kTooSlow);
  EXPECT_EQ(back.finished[0].record.row, "11,0.5,too_slow,\"a, b\"");
  EXPECT_EQ(back.finished[0].record.timing, "11,1,0,0.25,1.5");
  EXPECT_EQ(back.finished[0].case_s, 1.75);
  EXPECT_EQ(back.finished[1].record.id, 3);
  EXPECT_EQ(back.finished[1].record.row, "");

  for (size_t cut : {size_t{0}, size_t{5}, bytes.size() - 1}) {
    try {
      internal::DecodeReport(bytes.substr(0, cut), 2);
      ADD_FAILURE() << "a report cut at " << cut << " bytes was read";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("the report of rank 2: a torn message (" + std::to_string(cut) + " bytes"));
    }
  }
  EXPECT_THROW(internal::DecodeReport(bytes + "x", 2), Error);
}

TEST(MpiMessages, CaseIdsComeBackInOrder) {
  EXPECT_EQ(internal::DecodeIds(internal::EncodeIds({7, 0, 9999999})), (std::vector<long>{7, 0, 9999999}));
  EXPECT_TRUE(internal::DecodeIds(internal::EncodeIds({})).empty());  // the queue is empty
  EXPECT_THROW(internal::DecodeIds("abc"), Error);
}

}  // namespace
}  // namespace blockwork::studies::mpi
