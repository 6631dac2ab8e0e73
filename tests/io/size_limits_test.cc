// A diagram file past a size limit of framework/limits.h is refused at the
// block that crosses it, with that block's position, before the rest of the
// file is made. These are the fuzz corpus's oom_*.yaml (found while fuzzing,
// by probing the 2^20-entry sizes the mutations rarely reach), which took
// seconds and gigabytes before the witness limit and AddSystem's running sums.
#include <blockwork/framework/limits.h>
#include <blockwork/io/diagram_file.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace blockwork::io {
namespace {

using test::ErrorOf;
using ::testing::StartsWith;

// "blockwork: 1\nname: big\nblocks:\n" then `count` lines of `block` ("%d" is the index).
std::string File(int count, const std::string& block) {
  std::string text = "blockwork: 1\nname: big\nblocks:\n";
  for (int i = 1; i <= count; ++i) {
    std::string line = block;
    line.replace(line.find("%d"), 2, std::to_string(i));
    text += "  - " + line + "\n";
  }
  return text;
}

std::string BuildError(const std::string& text) {
  return ErrorOf([&] { BuildDiagram(ParseDiagramFile(text, "big.yaml")); });
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

TEST(DiagramFileSizeLimits, AWitnessPerEntryStopsAtTheLimitInTheFirstBlock) {
  const auto start = std::chrono::steady_clock::now();
  // A backlash declares two witnesses per entry: entry 32768's first is the 65,537th.
  EXPECT_EQ(BuildError(File(6, "{name: b%d, type: backlash, parameters: {width: 1, size: 1048576}}")),
            "big.yaml:4:5: DeclareWitnessFunction: witness 'u32768_up' would be witness function 65537 of system "
            "'b1', more than the limit of 65536 (limits::kMaxWitnesses)");
  EXPECT_LT(Seconds(start), 5.0);  // before the limits: 5 to 15 s (Release), out of memory under ASan
}

TEST(DiagramFileSizeLimits, WitnessesSummedOverTheBlocksStopAtTheBlockPastTheLimit) {
  const auto start = std::chrono::steady_clock::now();
  // One witness per entry: 60,000 fit, the second block's 120,000 do not (line 5).
  EXPECT_EQ(BuildError(File(50, "{name: a%d, type: abs, parameters: {size: 60000}}")),
            "big.yaml:5:5: AddSystem: diagram 'big' with system 'a2' would have 120000 witness functions, more than "
            "the limit of 65536 (limits::kMaxWitnesses)");
  // Summed over nested diagrams too: the second sub-diagram (lines 9-13) crosses it.
  std::string nested = "blockwork: 1\nname: big\nblocks:\n";
  for (int i = 1; i <= 3; ++i) {
    nested += "  - name: d" + std::to_string(i) + "\n    diagram:\n      blocks:\n" +
              "        - {name: a, type: abs, parameters: {size: 40000}}\n" +
              "      inputs: [{name: u, to: a.u}]\n";
  }
  EXPECT_THAT(BuildError(nested),
              StartsWith("big.yaml:9:5: AddSystem: diagram 'big' with system 'd2' would have 80000 witness functions"));
  EXPECT_LT(Seconds(start), 5.0);  // before the limits: 5 to 15 s (Release), out of memory under ASan
}

TEST(DiagramFileSizeLimits, ContextEntriesSummedOverTheBlocksStopAtTheBlockPastTheLimit) {
  const auto start = std::chrono::steady_clock::now();
  // Four outputs of 2^20 fill a context; the fifth step (line 8) is refused
  // before the other fifty-five are made.
  EXPECT_EQ(BuildError(File(60, "{name: s%d, type: step, parameters: {size: 1048576}}")),
            "big.yaml:8:5: AddSystem: diagram 'big' with system 's5' would need 5242880 numbers in a context, more "
            "than the limit of 4194304 (limits::kMaxContextEntries)");
  EXPECT_LT(Seconds(start), 5.0);  // before the limits: 5 to 15 s (Release), out of memory under ASan
  // At the limit the file builds.
  const BuiltDiagram full = BuildDiagram(ParseDiagramFile(File(4, "{name: s%d, type: step, parameters: {size: 1048576}}"), "full.yaml"));
  EXPECT_EQ(full.diagram->leaves().size(), 4u);
}

}  // namespace
}  // namespace blockwork::io
