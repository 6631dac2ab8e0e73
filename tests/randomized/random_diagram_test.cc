// Randomized diagram tests (fixed seeds, so every run checks the same cases).
//
// Hundreds of random diagrams of RandomBlock leaves (random port counts and
// sizes, random per-output feedthrough, random state, random wiring, random
// nesting up to 3 levels). For each one, against an oracle written here:
//  - Build throws an algebraic-loop Error exactly when the flattened port
//    graph has a cycle, and the reported path is a real simple cycle, named
//    relative to the diagram that reports it;
//  - the schedule lists every output once, each after every output it reads
//    through declared feedthrough;
//  - outputs and derivatives equal (bit for bit) an independent recursive
//    evaluation, for the nested diagram and for its flat twin;
//  - evaluation allocates nothing;
//  - a second Build of the same description gives the same schedule and the
//    same bits;
//  - every sub-diagram's exported output declares feedthrough from exactly
//    the exported inputs that reach it inside the sub-diagram.
#include <blockwork/framework/internal/access.h>
#include "random_diagram.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>

namespace blockwork {
namespace {

using test::PortGraphOracle;
using test::RandomDiagramBuilder;
using test::RandomDiagramSpec;
using test::ReferenceEvaluator;

constexpr int kCases = 600;
constexpr double kTime = 0.37;

bool SameBits(const double* a, const double* b, int n) {
  return n == 0 || std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
}

struct Attempt {
  std::unique_ptr<Diagram> diagram;
  std::vector<const LeafSystem*> leaves;
  std::string error;  // empty when Build succeeded
};

// Feedthrough of every exported output of every sub-diagram: exactly the
// exported inputs from which a path inside the sub-diagram reaches it.
void ExpectExportedFeedthroughMatchesReachability(const RandomDiagramSpec& spec, const PortGraphOracle& oracle,
                                                  const RandomDiagramBuilder& builder, int* checked, int* direct) {
  auto block_port = [](const std::string& name, int* b, int* k) {  // "b3_y1" -> 3, 1
    const auto us = name.find('_');
    *b = std::stoi(name.substr(1, us - 1));
    *k = std::stoi(name.substr(us + 2));
  };
  for (int g = 1; g < static_cast<int>(spec.groups.size()); ++g) {
    const Diagram* d = builder.group(g);
    if (d == nullptr) continue;
    auto inside = [&](int b) { return builder.InGroup(g, b); };
    for (int j = 0; j < d->num_output_ports(); ++j) {
      const OutputPort& out = d->get_output_port(OutputPortIndex(j));
      int a = 0, port = 0;
      block_port(out.name(), &a, &port);
      for (int i = 0; i < d->num_input_ports(); ++i) {
        int b = 0, k = 0;
        block_port(d->get_input_port(InputPortIndex(i)).name(), &b, &k);
        const bool expected = oracle.Reaches(oracle.InVertex(b, k), oracle.OutVertex(a, port), inside);
        EXPECT_EQ(out.HasDirectFeedthrough(InputPortIndex(i)), expected)
            << "g" << g << "." << out.name() << " from g" << g << "." << d->get_input_port(InputPortIndex(i)).name();
        ++*checked;
        *direct += expected ? 1 : 0;
      }
    }
  }
}

Attempt TryBuild(const RandomDiagramSpec& spec, const PortGraphOracle* oracle = nullptr, int* checked = nullptr,
                 int* direct = nullptr) {
  Attempt a;
  RandomDiagramBuilder builder(spec);
  try {
    a.diagram = builder.Build();
  } catch (const Error& e) {
    a.error = e.what();
  }
  a.leaves = builder.leaves();
  if (a.diagram && oracle != nullptr) ExpectExportedFeedthroughMatchesReachability(spec, *oracle, builder, checked, direct);
  return a;
}

// "path/b3.u0 -> path/b3.y1 -> ..." out of a Build message, and the diagram named.
std::vector<std::string> LoopTokens(const std::string& msg, std::string* diagram) {
  const std::string head = "Build: diagram '";
  const std::string key = "' has an algebraic loop: ";
  const auto h = msg.find(head);
  const auto k = msg.find(key);
  if (h == std::string::npos || k == std::string::npos) return {};
  *diagram = msg.substr(h + head.size(), k - h - head.size());
  const auto start = k + key.size();
  const auto end = msg.find(". ", start);  // names contain '.', never ". "
  const std::string path = msg.substr(start, end == std::string::npos ? std::string::npos : end - start);
  std::vector<std::string> tokens;
  size_t p = 0;
  while (true) {
    const auto q = path.find(" -> ", p);
    tokens.push_back(path.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 4;
  }
  return tokens;
}

// Path of block b relative to diagram `top` ("root" or "g<k>"): "g2/g5/b7".
std::string RelativePath(const RandomDiagramSpec& spec, int b, const std::string& top) {
  std::string path = test::BlockName(b);
  for (int g = spec.blocks[b].group; g > 0; g = spec.groups[g].parent) {
    if ("g" + std::to_string(g) == top) return path;
    path = "g" + std::to_string(g) + "/" + path;
  }
  return top == "root" ? path : "(outside " + top + ")/" + path;
}

// The reported loop must be a simple cycle of the oracle's port graph, with
// every port named by its path relative to the reporting diagram.
void ExpectRealCycle(const RandomDiagramSpec& spec, const PortGraphOracle& oracle, const std::string& msg) {
  std::string diagram;
  const std::vector<std::string> tokens = LoopTokens(msg, &diagram);
  ASSERT_GE(tokens.size(), 3u) << msg;  // at least u -> y -> u
  EXPECT_EQ(tokens.front(), tokens.back()) << msg;
  std::vector<int> vertices;
  for (const std::string& t : tokens) {
    const int v = oracle.VertexOf(t);
    ASSERT_GE(v, 0) << "unknown port '" << t << "' in: " << msg;
    const auto dot = t.rfind('.');
    const int b = std::stoi(t.substr(t.rfind('/', dot) == std::string::npos ? 1 : t.rfind('/', dot) + 2));
    EXPECT_EQ(t.substr(0, dot), RelativePath(spec, b, diagram)) << msg;
    vertices.push_back(v);
  }
  for (size_t k = 0; k + 1 < vertices.size(); ++k)
    EXPECT_TRUE(oracle.HasEdge(vertices[k], vertices[k + 1]))
        << "'" << tokens[k] << "' -> '" << tokens[k + 1] << "' is not an edge of the port graph: " << msg;
  std::set<int> distinct(vertices.begin(), vertices.end() - 1);
  EXPECT_EQ(distinct.size(), vertices.size() - 1) << "not a simple cycle: " << msg;
}

// Every output once; each after the outputs its feedthrough inputs read.
void ExpectScheduleRespectsDependencies(const RandomDiagramSpec& spec, const Attempt& a) {
  const Diagram& d = *a.diagram;
  std::map<std::pair<int, int>, int> position;  // (block, port) -> place in schedule
  std::vector<int> block_of_leaf(spec.blocks.size(), -1);
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    const int k = internal::DiagramAccess::leaf_index(d, *a.leaves[b]);
    ASSERT_GE(k, 0);
    block_of_leaf[k] = b;
  }
  int total = 0;
  for (const auto& b : spec.blocks) total += static_cast<int>(b.out_sizes.size());
  ASSERT_EQ(static_cast<int>(internal::DiagramAccess::schedule(d).size()), total);
  for (int p = 0; p < total; ++p) {
    const auto& fp = internal::DiagramAccess::schedule(d)[p];
    ASSERT_TRUE(position.insert({{block_of_leaf[fp.leaf], fp.port}, p}).second) << "output scheduled twice";
  }
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b)
    for (int j = 0; j < static_cast<int>(spec.blocks[b].out_sizes.size()); ++j)
      for (int i : spec.blocks[b].feedthrough[j]) {
        const test::Wire& w = spec.source[b][i];
        EXPECT_LT(position.at({w.block, w.port}), position.at({b, j}))
            << "b" << b << ".y" << j << " reads b" << w.block << ".y" << w.port << " through u" << i
            << " but is scheduled first";
      }
}

struct Evaluation {
  std::vector<std::vector<Vector>> outputs;  // per block, per port
  std::vector<Vector> derivatives;           // per block
  long allocations{0};
};

// Sets every block's state, poisons every output buffer with NaN (so a
// stale read shows), then evaluates outputs and derivatives 10 times while
// counting allocations.
Evaluation Evaluate(const RandomDiagramSpec& spec, const Attempt& a) {
  const Diagram& d = *a.diagram;
  auto ctx = d.CreateDefaultContext();
  ctx->SetTime(kTime);
  ReferenceEvaluator ref(spec, kTime);
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    Context& c = ctx->GetMutableSubsystemContext(*a.leaves[b]);
    if (spec.blocks[b].num_states > 0) c.get_mutable_continuous_state() = ref.State(b);
    for (int j = 0; j < a.leaves[b]->num_output_ports(); ++j)
      internal::ContextAccess::mutable_output_buffer(c, OutputPortIndex(j))
          .setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  Vector xdot = Vector::Constant(d.num_continuous_states(), std::numeric_limits<double>::quiet_NaN());
  Evaluation e;
  e.allocations = test::CountAllocations([&] {
    for (int k = 0; k < 10; ++k) {
      internal::SystemAccess::CalcAllOutputs(d, *ctx);
      d.CalcTimeDerivatives(*ctx, xdot);
    }
  });
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    const Context& c = ctx->GetSubsystemContext(*a.leaves[b]);
    e.outputs.emplace_back();
    for (int j = 0; j < a.leaves[b]->num_output_ports(); ++j)
      e.outputs.back().push_back(internal::ContextAccess::output_buffer(c, OutputPortIndex(j)));
    e.derivatives.push_back(xdot.segment(d.continuous_state_offset(*a.leaves[b]), spec.blocks[b].num_states));
  }
  return e;
}

void ExpectMatchesReference(const RandomDiagramSpec& spec, const Evaluation& e, const char* which) {
  ReferenceEvaluator ref(spec, kTime);
  for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
    for (int j = 0; j < static_cast<int>(spec.blocks[b].out_sizes.size()); ++j) {
      const Vector& expected = ref.Output(b, j);
      ASSERT_EQ(e.outputs[b][j].size(), expected.size());
      EXPECT_TRUE(SameBits(e.outputs[b][j].data(), expected.data(), static_cast<int>(expected.size())))
          << which << ": b" << b << ".y" << j << " = " << e.outputs[b][j].transpose() << ", expected "
          << expected.transpose();
    }
    const Vector expected = ref.Derivative(b);
    ASSERT_EQ(e.derivatives[b].size(), expected.size());
    EXPECT_TRUE(SameBits(e.derivatives[b].data(), expected.data(), static_cast<int>(expected.size())))
        << which << ": derivative of b" << b << " = " << e.derivatives[b].transpose() << ", expected "
        << expected.transpose();
  }
}

void ExpectSameBits(const Evaluation& x, const Evaluation& y, const char* which) {
  ASSERT_EQ(x.outputs.size(), y.outputs.size());
  for (size_t b = 0; b < x.outputs.size(); ++b) {
    for (size_t j = 0; j < x.outputs[b].size(); ++j)
      EXPECT_TRUE(SameBits(x.outputs[b][j].data(), y.outputs[b][j].data(), static_cast<int>(x.outputs[b][j].size())))
          << which << ": output b" << b << ".y" << j;
    EXPECT_TRUE(SameBits(x.derivatives[b].data(), y.derivatives[b].data(), static_cast<int>(x.derivatives[b].size())))
        << which << ": derivative of b" << b;
  }
}

TEST(RandomizedDiagrams, OracleFindsKnownCyclesOnly) {
  // Two one-in one-out blocks in a ring: a cycle exactly when both read
  // their input directly.
  for (int mask = 0; mask < 4; ++mask) {
    RandomDiagramSpec d;
    d.groups.push_back({-1, 0});
    for (int b = 0; b < 2; ++b) {
      test::RandomBlockSpec s;
      s.in_sizes = {1};
      s.out_sizes = {1};
      s.feedthrough = {(mask >> b) & 1 ? std::vector<int>{0} : std::vector<int>{}};
      s.weights = {{0.5}};
      s.offsets = {0.0};
      s.state_gain = {0.0};
      d.blocks.push_back(s);
    }
    d.source = {{{1, 0}}, {{0, 0}}};
    PortGraphOracle oracle(d);
    EXPECT_EQ(oracle.HasCycle(), mask == 3) << mask;
    EXPECT_TRUE(oracle.HasEdge(oracle.OutVertex(1, 0), oracle.InVertex(0, 0)));
    EXPECT_EQ(oracle.HasEdge(oracle.InVertex(0, 0), oracle.OutVertex(0, 0)), (mask & 1) == 1);
    EXPECT_EQ(oracle.VertexOf("g1/g2/b1.y0"), oracle.OutVertex(1, 0));
    EXPECT_EQ(oracle.VertexOf("b0.u1"), -1);  // no such port
    const Attempt a = TryBuild(d);
    EXPECT_EQ(a.error.empty(), mask != 3) << a.error;
  }
}

TEST(RandomizedDiagrams, BuildScheduleAndEvaluationAgreeWithIndependentOracle) {
  int cyclic = 0, acyclic = 0, nested_deep = 0, loops_inside_subdiagram = 0, feedthrough_pairs = 0,
      direct_pairs = 0;
  for (int seed = 0; seed < kCases; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(0x5eed0000u + static_cast<uint64_t>(seed));
    const RandomDiagramSpec spec = test::MakeRandomDiagram(rng, 10, 6);
    const RandomDiagramSpec flat_spec = test::Flattened(spec);
    const PortGraphOracle oracle(spec);
    const bool has_cycle = oracle.HasCycle();
    int max_depth = 0;
    for (const auto& b : spec.blocks) max_depth = std::max(max_depth, spec.groups[b.group].depth);
    if (max_depth >= 2) ++nested_deep;

    const Attempt nested = TryBuild(spec, &oracle, &feedthrough_pairs, &direct_pairs);
    const Attempt flat = TryBuild(flat_spec);
    if (has_cycle) {
      ++cyclic;
      ASSERT_FALSE(nested.error.empty()) << "Build missed an algebraic loop";
      ASSERT_FALSE(flat.error.empty()) << "Build missed an algebraic loop (flat twin)";
      ExpectRealCycle(spec, oracle, nested.error);
      ExpectRealCycle(flat_spec, oracle, flat.error);
      if (nested.error.find("Build: diagram 'root'") == std::string::npos) ++loops_inside_subdiagram;
    } else {
      ++acyclic;
      ASSERT_TRUE(nested.error.empty()) << "Build reported a loop that is not there: " << nested.error;
      ASSERT_TRUE(flat.error.empty()) << "Build reported a loop that is not there: " << flat.error;
      ExpectScheduleRespectsDependencies(spec, nested);
      ExpectScheduleRespectsDependencies(flat_spec, flat);

      const Evaluation en = Evaluate(spec, nested);
      const Evaluation ef = Evaluate(flat_spec, flat);
      EXPECT_EQ(en.allocations, 0) << "nested evaluation allocated";
      EXPECT_EQ(ef.allocations, 0) << "flat evaluation allocated";
      ExpectMatchesReference(spec, en, "nested");
      ExpectSameBits(en, ef, "nested vs flat twin");

      // A second Build of the same description: same schedule, same bits.
      const Attempt again = TryBuild(spec);
      ASSERT_TRUE(again.error.empty()) << again.error;
      using internal::DiagramAccess;
      const auto& again_schedule = DiagramAccess::schedule(*again.diagram);
      const auto& nested_schedule = DiagramAccess::schedule(*nested.diagram);
      ASSERT_EQ(again_schedule.size(), nested_schedule.size());
      for (size_t p = 0; p < nested_schedule.size(); ++p) {
        EXPECT_EQ(again_schedule[p].leaf, nested_schedule[p].leaf) << p;
        EXPECT_EQ(again_schedule[p].port, nested_schedule[p].port) << p;
      }
      EXPECT_EQ(DiagramAccess::initialization_order(*again.diagram), DiagramAccess::initialization_order(*nested.diagram));
      ExpectSameBits(Evaluate(spec, again), en, "second Build");
    }
    if (::testing::Test::HasFailure()) break;  // one clear failure, not hundreds
  }
  // The generator must actually exercise both outcomes and deep nesting.
  EXPECT_GT(cyclic, kCases / 5);
  EXPECT_GT(acyclic, kCases / 5);
  EXPECT_GT(nested_deep, kCases / 5);
  EXPECT_GT(loops_inside_subdiagram, 10);
  EXPECT_GT(feedthrough_pairs, 500);
  EXPECT_GT(direct_pairs, feedthrough_pairs / 10);  // both answers occur often
  EXPECT_LT(direct_pairs, feedthrough_pairs - feedthrough_pairs / 10);
  std::printf("[randomized] %d cases: %d with an algebraic loop (%d found inside a sub-diagram), %d acyclic, "
              "%d nested 2+ levels deep; %d exported (input, output) pairs checked, %d with feedthrough\n",
              kCases, cyclic, loops_inside_subdiagram, acyclic, nested_deep, feedthrough_pairs, direct_pairs);
}

}  // namespace
}  // namespace blockwork
