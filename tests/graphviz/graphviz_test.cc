// Tests of GetGraphvizString: golden files, determinism, depth limit,
// feedthrough marking, escaping, and (when `dot` is installed) that Graphviz
// accepts the text.
//
// Golden files live in tests/data/graphviz/. After an intended change of the
// output, regenerate them with
//   BLOCKWORK_UPDATE_GOLDEN=1 ./graphviz_tests
// and review the diff before committing.
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/graphviz.h>
#include <blockwork/framework/leaf_system.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork {
namespace {

// y = k u (direct feedthrough).
class Gain : public LeafSystem {
 public:
  Gain(std::string name, int n, double k) : LeafSystem(std::move(name)), k_(k) {
    u_ = DeclareInputPort("u", n);
    DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Gain::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = k_ * c.input(u_); }
  InputPortIndex u_;
  double k_;
};

// ẋ = −x + u, y = x (no feedthrough).
class Lag : public LeafSystem {
 public:
  Lag(std::string name, int n) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", n);
    DeclareVectorOutputPort("y", n, Feedthrough::None(), &Lag::CalcY);
    DeclareContinuousState(n);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot = c.input(u_) - c.continuous_state();
  }
  InputPortIndex u_;
};

// s = a − b (feedthrough from both inputs).
class Difference : public LeafSystem {
 public:
  Difference(std::string name, int n) : LeafSystem(std::move(name)) {
    a_ = DeclareInputPort("a", n);
    b_ = DeclareInputPort("b", n);
    DeclareVectorOutputPort("s", n, Feedthrough::All(), &Difference::CalcS);
  }

 private:
  void CalcS(const Context& c, VectorRef s) const { s = c.input(a_) - c.input(b_); }
  InputPortIndex a_, b_;
};

// A block whose names need escaping in a record label.
class OddNames : public LeafSystem {
 public:
  OddNames() : LeafSystem("odd{1}|<2>") {
    DeclareInputPort("a|b", 1);
    DeclareInputPort("<c>", 1);
    DeclareInputPort("{q}", 1);
    DeclareInputPort("back\\slash", 1);
    DeclareVectorOutputPort("x>y", 1, Feedthrough::None(), [](const Context&, VectorRef y) { y.setZero(); });
  }
};

// filter: lag -> scale (no feedthrough from "in" to "out").
std::unique_ptr<Diagram> BuildFilter() {
  DiagramBuilder b("filter");
  auto* lag = b.AddSystem<Lag>("lag", 2);
  auto* scale = b.AddSystem<Gain>("scale", 2, 0.5);
  b.Connect(lag->get_output_port(), scale->get_input_port());
  b.ExportInput(lag->get_input_port(), "in");
  b.ExportOutput(scale->get_output_port(), "out");
  return b.Build();
}

// ctrl: err = r − y, u = k err (feedthrough r,y -> u); f = filter(u) (none).
std::unique_ptr<Diagram> BuildController() {
  DiagramBuilder b("ctrl");
  auto* err = b.AddSystem<Difference>("err", 2);
  auto* k = b.AddSystem<Gain>("k", 2, 3.0);
  auto* filter = b.AddSystem(BuildFilter());
  b.Connect(err->get_output_port(), k->get_input_port());
  b.Connect(k->get_output_port(), filter->get_input_port("in"));
  b.ExportInput(err->get_input_port("a"), "r");
  b.ExportInput(err->get_input_port("b"), "y");
  b.ExportOutput(k->get_output_port(), "u");
  b.ExportOutput(filter->get_output_port("out"), "f");
  return b.Build();
}

// loop (two levels of nesting: loop > ctrl > filter). The exported input r
// fans out to ctrl.r and ff.u; plant.y fans out to ctrl.y, monitor.u and the
// exported output x.
std::unique_ptr<Diagram> BuildLoop() {
  DiagramBuilder b("loop");
  auto* ctrl = b.AddSystem(BuildController());
  auto* plant = b.AddSystem<Lag>("plant", 2);
  auto* monitor = b.AddSystem<Gain>("monitor", 2, 1.0);
  auto* ff = b.AddSystem<Gain>("ff", 2, 0.1);
  b.Connect(ctrl->get_output_port("u"), plant->get_input_port());
  b.Connect(plant->get_output_port(), ctrl->get_input_port("y"));
  b.Connect(plant->get_output_port(), monitor->get_input_port());
  b.ExportInput(ctrl->get_input_port("r"), "r");
  b.ExportInput(ff->get_input_port(), "r");
  b.ExportOutput(plant->get_output_port(), "x");
  b.ExportOutput(monitor->get_output_port(), "m");
  b.ExportOutput(ff->get_output_port(), "ff");
  return b.Build();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Byte-for-byte comparison with tests/data/graphviz/<name>.dot, or rewrite
// the golden file when BLOCKWORK_UPDATE_GOLDEN=1.
void ExpectMatchesGolden(const std::string& actual, const std::string& name) {
  const std::string golden = std::string(BLOCKWORK_SOURCE_DIR) + "/tests/data/graphviz/" + name + ".dot";
  const char* update = std::getenv("BLOCKWORK_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(golden, std::ios::binary) << actual;
    std::cout << "[golden] rewrote " << golden << "\n";
    return;
  }
  const std::string expected = ReadFile(golden);
  if (actual == expected) return;
  const std::string actual_path = std::string(BLOCKWORK_BINARY_DIR) + "/graphviz_" + name + ".actual.dot";
  std::ofstream(actual_path, std::ios::binary) << actual;
  const auto a = Lines(actual), e = Lines(expected);
  size_t k = 0;
  while (k < a.size() && k < e.size() && a[k] == e[k]) ++k;
  ADD_FAILURE() << "Graphviz output differs from golden file " << golden << " (" << e.size()
                << " lines) at line " << k + 1 << ":\n  expected: " << (k < e.size() ? e[k] : "<end of file>")
                << "\n  actual:   " << (k < a.size() ? a[k] : "<end of file>") << "\nFull output written to "
                << actual_path << "; see `diff " << golden << " " << actual_path
                << "`.\nIf the change is intended, rerun with BLOCKWORK_UPDATE_GOLDEN=1 to rewrite the golden file.";
}

// "from -> to" of every edge line, and of the marked ones.
struct Edges {
  std::set<std::string> all, marked;
};
Edges ParseEdges(const std::string& dot) {
  Edges edges;
  for (const std::string& line : Lines(dot)) {
    const auto arrow = line.find(" -> ");
    if (arrow == std::string::npos) continue;
    const auto begin = line.find_first_not_of(' ');
    auto end = line.find_first_of(" ;", arrow + 4);
    const std::string edge = line.substr(begin, end - begin);
    edges.all.insert(edge);
    if (line.find("penwidth=2") != std::string::npos) edges.marked.insert(edge);
  }
  return edges;
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Graphviz, NestedDiagramMatchesGoldenFile) {
  const auto loop = BuildLoop();
  ExpectMatchesGolden(GetGraphvizString(*loop), "nested_default");
}

TEST(Graphviz, AllOptionsMatchGoldenFile) {
  const auto loop = BuildLoop();
  GraphvizOptions o;
  o.mark_feedthrough = true;
  o.show_port_sizes = true;
  o.title = "closed \"loop\"";
  ExpectMatchesGolden(GetGraphvizString(*loop, o), "nested_all_options");
}

TEST(Graphviz, StructureOfTheNestedDiagram) {
  const std::string dot = GetGraphvizString(*BuildLoop());
  // Three clusters, labelled with the diagram names.
  EXPECT_TRUE(Contains(dot, "subgraph cluster_loop {\n    label=\"loop\";"));
  EXPECT_TRUE(Contains(dot, "subgraph cluster_loop__ctrl {\n      label=\"ctrl\";"));
  EXPECT_TRUE(Contains(dot, "subgraph cluster_loop__ctrl__filter {\n        label=\"filter\";"));
  // A leaf record: inputs left, name, outputs right, with port ids.
  EXPECT_TRUE(Contains(dot, "blk_loop__ctrl__err [shape=Mrecord, label=\"{{<i0> a|<i1> b}|err|{<o0> s}}\"];"));
  const Edges e = ParseEdges(dot);
  const std::set<std::string> expected = {
      // filter
      "in_loop__ctrl__filter_0 -> blk_loop__ctrl__filter__lag:i0",
      "blk_loop__ctrl__filter__lag:o0 -> blk_loop__ctrl__filter__scale:i0",
      "blk_loop__ctrl__filter__scale:o0 -> out_loop__ctrl__filter_0",
      // ctrl
      "in_loop__ctrl_0 -> blk_loop__ctrl__err:i0",
      "in_loop__ctrl_1 -> blk_loop__ctrl__err:i1",
      "blk_loop__ctrl__err:o0 -> blk_loop__ctrl__k:i0",
      "blk_loop__ctrl__k:o0 -> in_loop__ctrl__filter_0",
      "blk_loop__ctrl__k:o0 -> out_loop__ctrl_0",
      "out_loop__ctrl__filter_0 -> out_loop__ctrl_1",
      // loop: exported input r fans out to ctrl and ff; plant.y fans out
      "in_loop_0 -> in_loop__ctrl_0",
      "in_loop_0 -> blk_loop__ff:i0",
      "out_loop__ctrl_0 -> blk_loop__plant:i0",
      "blk_loop__plant:o0 -> in_loop__ctrl_1",
      "blk_loop__plant:o0 -> blk_loop__monitor:i0",
      "blk_loop__plant:o0 -> out_loop_0",
      "blk_loop__monitor:o0 -> out_loop_1",
      "blk_loop__ff:o0 -> out_loop_2",
  };
  EXPECT_EQ(e.all, expected);
  EXPECT_TRUE(e.marked.empty());  // marking is off by default
  EXPECT_FALSE(Contains(dot, "label=\"2\""));  // sizes are off by default
}

TEST(Graphviz, TwoBuildsGiveIdenticalText) {
  GraphvizOptions o;
  o.mark_feedthrough = true;
  o.show_port_sizes = true;
  // Different allocations (and, likely, different addresses) for the same structure.
  const auto first = BuildLoop();
  std::vector<std::unique_ptr<Diagram>> padding;
  for (int k = 0; k < 3; ++k) padding.push_back(BuildFilter());
  const auto second = BuildLoop();
  EXPECT_EQ(GetGraphvizString(*first, o), GetGraphvizString(*second, o));
  EXPECT_EQ(GetGraphvizString(*first), GetGraphvizString(*second));
}

TEST(Graphviz, MaxDepthCollapsesNestedDiagrams) {
  const auto loop = BuildLoop();
  GraphvizOptions o;

  o.max_depth = 1;  // loop expanded, ctrl a single block
  std::string dot = GetGraphvizString(*loop, o);
  EXPECT_TRUE(Contains(dot, "subgraph cluster_loop {"));
  EXPECT_FALSE(Contains(dot, "cluster_loop__ctrl"));
  for (const char* inner : {"err", "scale", "lag", "filter"}) EXPECT_FALSE(Contains(dot, inner)) << inner;
  EXPECT_TRUE(Contains(dot, "blk_loop__ctrl [shape=record, style=filled, fillcolor=\"#eeeeee\", "
                            "label=\"{{<i0> r|<i1> y}|ctrl|{<o0> u|<o1> f}}\"];"));
  Edges e = ParseEdges(dot);
  EXPECT_EQ(e.all.count("in_loop_0 -> blk_loop__ctrl:i0"), 1u);
  EXPECT_EQ(e.all.count("blk_loop__ctrl:o0 -> blk_loop__plant:i0"), 1u);
  EXPECT_EQ(e.all.count("blk_loop__plant:o0 -> blk_loop__ctrl:i1"), 1u);
  EXPECT_EQ(e.all.size(), 8u);  // the 8 edges of the loop level only

  o.max_depth = 2;  // ctrl expanded, filter a single block
  dot = GetGraphvizString(*loop, o);
  EXPECT_TRUE(Contains(dot, "subgraph cluster_loop__ctrl {"));
  EXPECT_TRUE(Contains(dot, "blk_loop__ctrl__err"));
  EXPECT_FALSE(Contains(dot, "cluster_loop__ctrl__filter"));
  EXPECT_FALSE(Contains(dot, "scale"));
  EXPECT_FALSE(Contains(dot, "lag"));
  EXPECT_TRUE(Contains(dot, "blk_loop__ctrl__filter [shape=record"));
  EXPECT_EQ(ParseEdges(dot).all.size(), 14u);  // 8 + the 6 of ctrl

  o.max_depth = 0;  // the whole diagram as one block, no edges
  dot = GetGraphvizString(*loop, o);
  EXPECT_FALSE(Contains(dot, "cluster"));
  EXPECT_TRUE(Contains(dot, "label=\"{{<i0> r}|loop|{<o0> x|<o1> m|<o2> ff}}\""));
  EXPECT_TRUE(ParseEdges(dot).all.empty());

  o.max_depth = -1;  // unlimited equals a limit deeper than the tree
  GraphvizOptions deep;
  deep.max_depth = 3;
  EXPECT_EQ(GetGraphvizString(*loop, o), GetGraphvizString(*loop, deep));

  o.max_depth = -2;
  EXPECT_THROW(GetGraphvizString(*loop, o), Error);
}

TEST(Graphviz, MarkFeedthroughMarksExactlyTheDirectPaths) {
  const auto loop = BuildLoop();
  GraphvizOptions o;
  o.mark_feedthrough = true;
  const std::string dot = GetGraphvizString(*loop, o);
  const Edges e = ParseEdges(dot);
  // By hand: an edge is marked when its target input is read directly by an
  // output of its block (lag/plant never; gains, err always; ctrl's inputs r
  // and y reach ctrl.u directly; filter's input does not reach its output),
  // or when it ends on an exported output that has direct feedthrough
  // (ctrl.u from r,y; loop.ff from r; ctrl.f, filter.out, loop.x, loop.m: none).
  const std::set<std::string> expected = {
      "blk_loop__ctrl__filter__lag:o0 -> blk_loop__ctrl__filter__scale:i0",
      "in_loop__ctrl_0 -> blk_loop__ctrl__err:i0",
      "in_loop__ctrl_1 -> blk_loop__ctrl__err:i1",
      "blk_loop__ctrl__err:o0 -> blk_loop__ctrl__k:i0",
      "blk_loop__ctrl__k:o0 -> out_loop__ctrl_0",
      "in_loop_0 -> in_loop__ctrl_0",
      "in_loop_0 -> blk_loop__ff:i0",
      "blk_loop__plant:o0 -> in_loop__ctrl_1",
      "blk_loop__plant:o0 -> blk_loop__monitor:i0",
      "blk_loop__ff:o0 -> out_loop_2",
  };
  EXPECT_EQ(e.marked, expected);
  EXPECT_EQ(e.all.size(), 17u);
  // Notes inside the records: which inputs each output reads directly.
  EXPECT_TRUE(Contains(dot, "label=\"{{<i0> a|<i1> b}|{err|a,b\\ -\\>\\ s}|{<o0> s}}\""));
  EXPECT_TRUE(Contains(dot, "label=\"{{<i0> u}|plant|{<o0> y}}\""));  // no note: no feedthrough

  // A collapsed diagram carries the diagram-level feedthrough in its note,
  // and edges into it are marked by that feedthrough.
  o.max_depth = 1;
  const std::string collapsed = GetGraphvizString(*loop, o);
  EXPECT_TRUE(Contains(collapsed, "label=\"{{<i0> r|<i1> y}|{ctrl|r,y\\ -\\>\\ u}|{<o0> u|<o1> f}}\""));
  const Edges c = ParseEdges(collapsed);
  EXPECT_EQ(c.marked, (std::set<std::string>{"in_loop_0 -> blk_loop__ctrl:i0", "in_loop_0 -> blk_loop__ff:i0",
                                             "blk_loop__plant:o0 -> blk_loop__ctrl:i1",
                                             "blk_loop__plant:o0 -> blk_loop__monitor:i0",
                                             "blk_loop__ff:o0 -> out_loop_2"}));
}

TEST(Graphviz, PortSizesLabelEdges) {
  DiagramBuilder b("sizes");
  auto* a = b.AddSystem<Gain>("a", 3, 1.0);
  auto* c = b.AddSystem<Lag>("c", 3);
  b.Connect(a->get_output_port(), c->get_input_port());
  b.ExportInput(a->get_input_port(), "in");
  const auto d = b.Build();
  GraphvizOptions o;
  o.show_port_sizes = true;
  const std::string dot = GetGraphvizString(*d, o);
  EXPECT_TRUE(Contains(dot, "  in_sizes_0 -> blk_sizes__a:i0 [label=\"3\"];\n"));
  EXPECT_TRUE(Contains(dot, "  blk_sizes__a:o0 -> blk_sizes__c:i0 [label=\"3\"];\n"));
}

TEST(Graphviz, SanitizedIdsStayUnique) {
  // "x/a/b" and "x/a__b" both sanitize to x__a__b; the later one gets a suffix.
  DiagramBuilder inner("a");
  auto* b = inner.AddSystem<Gain>("b", 1, 1.0);
  inner.ExportInput(b->get_input_port(), "u");
  inner.ExportOutput(b->get_output_port(), "y");
  DiagramBuilder outer("x");
  auto* a = outer.AddSystem(inner.Build());
  auto* ab = outer.AddSystem<Gain>("a__b", 1, 1.0);
  outer.Connect(a->get_output_port("y"), ab->get_input_port());
  outer.ExportInput(a->get_input_port("u"), "u");
  const std::string dot = GetGraphvizString(*outer.Build());
  EXPECT_TRUE(Contains(dot, "blk_x__a__b [shape=Mrecord, label=\"{{<i0> u}|b|{<o0> y}}\"];"));
  EXPECT_TRUE(Contains(dot, "blk_x__a__b_2 [shape=Mrecord, label=\"{{<i0> u}|a__b|{<o0> y}}\"];"));
  EXPECT_TRUE(Contains(dot, "out_x__a_0 -> blk_x__a__b_2:i0;"));
}

TEST(Graphviz, EscapesRecordSpecialCharacters) {
  OddNames odd;
  const std::string dot = GetGraphvizString(odd);
  // (Quotes and spaces are refused in names now; record labels still escape them in titles.)
  EXPECT_TRUE(Contains(dot, "blk_odd_1___2_ [shape=Mrecord, label=\"{{<i0> a\\|b|<i1> \\<c\\>|<i2> \\{q\\}|"
                            "<i3> back\\\\slash}|odd\\{1\\}\\|\\<2\\>|{<o0> x\\>y}}\"];"))
      << dot;
}

TEST(Graphviz, LeafAloneIsOneNode) {
  Gain gain("g", 1, 2.0);
  GraphvizOptions o;
  o.title = "one block";
  const std::string dot = GetGraphvizString(gain, o);
  EXPECT_EQ(dot,
            "digraph blockwork {\n"
            "  graph [rankdir=LR, fontname=\"Helvetica\", fontsize=12, label=\"one block\", labelloc=t];\n"
            "  node [fontname=\"Helvetica\", fontsize=10];\n"
            "  edge [fontname=\"Helvetica\", fontsize=9];\n"
            "  blk_g [shape=Mrecord, label=\"{{<i0> u}|g|{<o0> y}}\"];\n"
            "}\n");
}

TEST(Graphviz, RankdirTopToBottomDropsTheOuterBraces) {
  Gain gain("g", 1, 2.0);
  GraphvizOptions o;
  o.rankdir = "TB";
  const std::string dot = GetGraphvizString(gain, o);
  EXPECT_TRUE(Contains(dot, "rankdir=TB"));
  EXPECT_TRUE(Contains(dot, "label=\"{<i0> u}|g|{<o0> y}\""));
  o.rankdir = "sideways";
  try {
    GetGraphvizString(gain, o);
    FAIL() << "expected an Error";
  } catch (const Error& err) {
    EXPECT_TRUE(Contains(err.what(), "rankdir")) << err.what();
    EXPECT_TRUE(Contains(err.what(), "sideways")) << err.what();
  }
}

TEST(Graphviz, DotAcceptsTheOutput) {
  if (std::system("command -v dot > /dev/null 2>&1") != 0) GTEST_SKIP() << "the `dot` program is not installed";
  const auto loop = BuildLoop();
  OddNames odd;
  struct Case {
    std::string name;
    const System* system;
    GraphvizOptions options;
  };
  std::vector<Case> cases;
  cases.push_back({"default", loop.get(), {}});
  GraphvizOptions all;
  all.mark_feedthrough = true;
  all.show_port_sizes = true;
  all.title = "closed \"loop\" {x|y}";
  cases.push_back({"all", loop.get(), all});
  GraphvizOptions depth1 = all;
  depth1.max_depth = 1;
  cases.push_back({"depth1", loop.get(), depth1});
  GraphvizOptions tb = all;
  tb.rankdir = "TB";
  cases.push_back({"tb", loop.get(), tb});
  cases.push_back({"odd", &odd, all});
  for (const Case& c : cases) {
    const std::string base = std::string(BLOCKWORK_BINARY_DIR) + "/graphviz_dot_check_" + c.name;
    std::ofstream(base + ".dot", std::ios::binary) << GetGraphvizString(*c.system, c.options);
    const std::string cmd = "dot -Tsvg '" + base + ".dot' -o '" + base + ".svg' 2> '" + base + ".err'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << c.name << ": " << ReadFile(base + ".err");
    // Graphviz prints warnings (bad attributes, syntax it recovered from) on stderr.
    EXPECT_EQ(ReadFile(base + ".err"), "") << c.name;
    EXPECT_TRUE(Contains(ReadFile(base + ".svg"), "<svg")) << c.name;
  }
}

}  // namespace
}  // namespace blockwork
