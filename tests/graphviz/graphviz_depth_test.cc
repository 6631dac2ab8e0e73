// GetGraphvizString on deeply nested diagrams: the text grows linearly with
// the nesting depth (short ids, bounded indentation), and by default nesting
// beyond GraphvizOptions::max_depth is folded into one block, deep enough for
// any real diagram and shallow enough for Graphviz's `dot` to lay it out
// (dot 2.43 crashes at 256 nested clusters; see docs/graphviz.md).
//
// The chains stay at most 800 levels deep: DiagramBuilder::Build may refuse
// deeper nesting.
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/graphviz.h>
#include <blockwork/framework/leaf_system.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace blockwork {
namespace {

// y = u.
class Pass : public LeafSystem {
 public:
  explicit Pass(std::string name) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, Feedthrough::On({u_}), &Pass::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.input(u_); }
  InputPortIndex u_;
};

// `levels` diagrams, each holding the next one and a leaf: in -> (the next
// diagram) -> leaf -> out, the innermost one in -> leaf -> out. Every
// diagram is named "level", every leaf "pass", as a generated model would.
std::unique_ptr<Diagram> BuildChain(int levels) {
  std::unique_ptr<Diagram> inner;
  for (int k = levels; k >= 1; --k) {
    DiagramBuilder b("level");
    auto* pass = b.AddSystem<Pass>("pass");
    if (inner) {
      auto* next = b.AddSystem(std::move(inner));
      b.ExportInput(next->get_input_port("in"), "in");
      b.Connect(next->get_output_port("out"), pass->get_input_port());
    } else {
      b.ExportInput(pass->get_input_port(), "in");
    }
    b.ExportOutput(pass->get_output_port(), "out");
    inner = b.Build();
  }
  return inner;
}

size_t CountOf(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

size_t LongestLine(const std::string& text) {
  size_t longest = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) longest = std::max(longest, line.size());
  return longest;
}

TEST(GraphvizDepth, TextGrowsLinearlyWithTheNestingDepth) {
  GraphvizOptions all;
  all.max_depth = -1;  // every level expanded
  const std::string shallow = GetGraphvizString(*BuildChain(80), all);
  const std::string deep = GetGraphvizString(*BuildChain(800), all);
  ASSERT_EQ(CountOf(shallow, "subgraph cluster_"), 80u);
  ASSERT_EQ(CountOf(deep, "subgraph cluster_"), 800u);
  const double ratio = double(deep.size()) / double(shallow.size());
  // Linear: 10 times the levels, about 10 times the text. Path-long ids and
  // depth-long indentation made it about 100 times (47 MB at 1,000 levels).
  std::cout << "[ note ] 80 levels: " << shallow.size() << " bytes, 800 levels: " << deep.size() << " bytes\n";
  EXPECT_LT(ratio, 12.0) << "80 levels: " << shallow.size() << " bytes, 800 levels: " << deep.size() << " bytes";
  // No line grows with the depth either (ids and indentation are bounded;
  // only the digits of a short id's number grow).
  EXPECT_LT(LongestLine(deep), 200u);
  EXPECT_LE(LongestLine(deep), LongestLine(shallow) + 8);
}

TEST(GraphvizDepth, DefaultFoldsNestingBeyondTheDefaultDepth) {
  const int depth = GraphvizOptions{}.max_depth;
  ASSERT_GT(depth, 10) << "the default must draw real diagrams whole and fold only deep nesting";
  const auto chain = BuildChain(depth + 50);
  const std::string dot = GetGraphvizString(*chain);
  // Depths 0 .. max_depth - 1 are clusters; the diagram at depth max_depth is
  // one grey record block, and nothing inside it is drawn.
  EXPECT_EQ(CountOf(dot, "subgraph cluster_"), size_t(depth));
  EXPECT_EQ(CountOf(dot, "[shape=record, style=filled"), 1u);
  EXPECT_EQ(CountOf(dot, "[shape=Mrecord"), size_t(depth));  // one leaf per expanded level
  // -1 still draws every level.
  GraphvizOptions all;
  all.max_depth = -1;
  EXPECT_EQ(CountOf(GetGraphvizString(*chain, all), "subgraph cluster_"), size_t(depth + 50));
}

TEST(GraphvizDepth, DotLaysOutTheDefaultOutputOfADeepChain) {
  if (std::system("command -v dot > /dev/null 2>&1") != 0) GTEST_SKIP() << "the `dot` program is not installed";
  if (std::system("command -v timeout > /dev/null 2>&1") != 0) GTEST_SKIP() << "no `timeout` to bound dot's run";
  // 300 levels fully expanded make dot 2.43 fail ("trouble in init_rank",
  // then a crash) from 256 levels on; folded at the default depth it is laid
  // out in well under a second.
  const auto chain = BuildChain(300);
  const std::string base = std::string(BLOCKWORK_BINARY_DIR) + "/graphviz_depth_check";
  std::ofstream(base + ".dot", std::ios::binary) << GetGraphvizString(*chain);
  const std::string cmd =
      "timeout 60 dot -Tsvg '" + base + ".dot' -o '" + base + ".svg' 2> '" + base + ".err'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "dot failed on the default output of a 300-level chain; see " << base
                                         << ".err";
}

}  // namespace
}  // namespace blockwork
