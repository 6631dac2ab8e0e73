// Random diagrams for the randomized tests: a plain-data description
// (blocks with random ports, feedthrough, state; random wiring; a random tree
// of sub-diagrams), a leaf block that realizes one block description, an
// independent port-graph oracle (cycle test, edges) and an independent
// reference evaluation of every output and derivative.
//
// The oracle and the reference evaluation share nothing with the framework
// except the block's own formula (RandomBlockFormula), so they can catch a
// wrong schedule, an unreported or invented loop, or wrong flattening.
#pragma once

#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace blockwork::test {

struct RandomBlockSpec {
  std::vector<int> in_sizes;
  std::vector<int> out_sizes;
  std::vector<std::vector<int>> feedthrough;  // per output: sorted input indices it reads
  std::vector<std::vector<double>> weights;   // per output, per input: weight (used where read)
  std::vector<double> offsets;                // per output
  std::vector<double> state_gain;             // per output: weight of sum(x) (0 without state)
  int num_states{0};                          // 0 (stateless), 1 or 2
  std::vector<double> decay;                  // per state
  double input_gain{0.0};                     // derivatives read every input
  int group{0};                               // sub-diagram holding this block (0: root)
};

struct RandomGroupSpec {
  int parent{-1};  // -1 for the root (group 0)
  int depth{0};
};

struct Wire {
  int block;  // source block
  int port;   // its output port
};

struct RandomDiagramSpec {
  std::vector<RandomBlockSpec> blocks;
  std::vector<RandomGroupSpec> groups;  // groups[0] is the root
  std::vector<std::vector<Wire>> source;  // source[b][i]: what feeds input i of block b
};

inline std::string BlockName(int b) { return "b" + std::to_string(b); }

/// Output j of a block: y(r) = offset_j + tanh(0.1 r + sum_{i in ft_j} w_ji sum(u_i)
/// + g_j sum(x) + 0.3 t). `input_sum(i)` returns sum(u_i). Shared by the block
/// and the reference evaluation so that both compute the same bits.
template <class InputSum, class Out>
void RandomBlockOutput(const RandomBlockSpec& s, int j, InputSum&& input_sum, double state_sum, double t, Out&& y) {
  double acc = s.state_gain[j] * state_sum + 0.3 * t;
  for (int i : s.feedthrough[j]) acc += s.weights[j][i] * input_sum(i);
  for (int r = 0; r < s.out_sizes[j]; ++r) y(r) = s.offsets[j] + std::tanh(0.1 * r + acc);
}

/// ẋ_r = -decay_r x_r + input_gain * sum over all inputs of sum(u_i) + 1.
template <class InputSum, class State, class Out>
void RandomBlockDerivative(const RandomBlockSpec& s, InputSum&& input_sum, const State& x, Out&& xdot) {
  double in = 1.0;
  for (int i = 0; i < static_cast<int>(s.in_sizes.size()); ++i) in += s.input_gain * input_sum(i);
  for (int r = 0; r < s.num_states; ++r) xdot(r) = -s.decay[r] * x(r) + in;
}

/// The leaf block that realizes one RandomBlockSpec.
class RandomBlock : public LeafSystem {
 public:
  RandomBlock(const RandomBlockSpec& spec, std::string name) : LeafSystem(std::move(name)), s_(spec) {
    for (int n : s_.in_sizes) DeclareInputPort("", n);
    const int n_in = static_cast<int>(s_.in_sizes.size());
    for (int j = 0; j < static_cast<int>(s_.out_sizes.size()); ++j) {
      // Exercise all three ways of declaring feedthrough.
      const auto& ft = s_.feedthrough[j];
      Feedthrough decl = Feedthrough::None();
      if (static_cast<int>(ft.size()) == n_in && n_in > 0 && j % 2 == 0) {
        decl = Feedthrough::All();
      } else if (!ft.empty() || j % 2 == 1) {
        std::vector<InputPortIndex> list;
        for (int i : ft) list.emplace_back(i);
        decl = Feedthrough::On(list);  // possibly an empty list
      }
      DeclareVectorOutputPort("", s_.out_sizes[j], decl, [this, j](const Context& c, VectorRef y) {
        const double xs = s_.num_states > 0 ? c.continuous_state().sum() : 0.0;
        RandomBlockOutput(s_, j, [&c](int i) { return c.input(InputPortIndex(i)).sum(); }, xs, c.time(), y);
      });
    }
    if (s_.num_states > 0) DeclareContinuousState(Vector::Zero(s_.num_states));
  }
  /// The description it realizes (what a saver writes, tests/io/randomized_save_test.cc).
  const RandomBlockSpec& spec() const { return s_; }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    RandomBlockDerivative(s_, [&c](int i) { return c.input(InputPortIndex(i)).sum(); }, c.continuous_state(), xdot);
  }
  RandomBlockSpec s_;
};

/// Draws a random diagram description. `feedthrough_p` is the probability
/// that an output reads a given input; `max_groups` sub-diagrams, nested at
/// most 3 levels below the root.
inline RandomDiagramSpec MakeRandomDiagram(std::mt19937_64& rng, int max_blocks, int max_groups) {
  auto uni = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto real = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  RandomDiagramSpec d;
  const int n_blocks = uni(1, max_blocks);
  const double feedthrough_p = real(0.0, 0.7);
  d.blocks.resize(n_blocks);
  // Outputs first, so that every input size has at least one output to read.
  std::set<int> out_sizes_present;
  for (auto& b : d.blocks) {
    const int n_out = uni(1, 3);
    for (int j = 0; j < n_out; ++j) {
      b.out_sizes.push_back(uni(1, 2));
      out_sizes_present.insert(b.out_sizes.back());
    }
  }
  const std::vector<int> sizes(out_sizes_present.begin(), out_sizes_present.end());
  for (auto& b : d.blocks) {
    const int n_in = uni(0, 3);
    for (int i = 0; i < n_in; ++i) b.in_sizes.push_back(sizes[uni(0, static_cast<int>(sizes.size()) - 1)]);
    const int n_out = static_cast<int>(b.out_sizes.size());
    b.feedthrough.resize(n_out);
    b.weights.assign(n_out, std::vector<double>(n_in));
    for (int j = 0; j < n_out; ++j) {
      for (int i = 0; i < n_in; ++i) {
        if (real(0.0, 1.0) < feedthrough_p) b.feedthrough[j].push_back(i);
        b.weights[j][i] = real(-1.5, 1.5);
      }
      b.offsets.push_back(real(-1.0, 1.0));
    }
    b.num_states = uni(0, 2);
    for (int j = 0; j < n_out; ++j) b.state_gain.push_back(b.num_states > 0 ? real(-1.0, 1.0) : 0.0);
    for (int r = 0; r < b.num_states; ++r) b.decay.push_back(real(0.1, 3.0));
    b.input_gain = real(-0.5, 0.5);
  }
  // Wiring: every input reads a random output of its size (possibly its own block's).
  d.source.resize(n_blocks);
  for (int b = 0; b < n_blocks; ++b)
    for (int n : d.blocks[b].in_sizes) {
      std::vector<Wire> candidates;
      for (int a = 0; a < n_blocks; ++a)
        for (int j = 0; j < static_cast<int>(d.blocks[a].out_sizes.size()); ++j)
          if (d.blocks[a].out_sizes[j] == n) candidates.push_back({a, j});
      d.source[b].push_back(candidates[uni(0, static_cast<int>(candidates.size()) - 1)]);
    }
  // A random tree of sub-diagrams, at most 3 levels below the root.
  d.groups.push_back({-1, 0});
  const int n_groups = uni(0, max_groups);
  for (int g = 1; g <= n_groups; ++g) {
    int parent = uni(0, g - 1);
    while (d.groups[parent].depth >= 3) parent = d.groups[parent].parent;
    d.groups.push_back({parent, d.groups[parent].depth + 1});
  }
  for (auto& b : d.blocks) b.group = uni(0, n_groups);
  return d;
}

/// The same blocks and wiring, all directly in the root.
inline RandomDiagramSpec Flattened(RandomDiagramSpec d) {
  d.groups.resize(1);
  for (auto& b : d.blocks) b.group = 0;
  return d;
}

// ---- the oracle: the flattened port graph, by hand ----------------------

/// Vertices: for every block, its inputs then its outputs. Edges: an output
/// to every input it feeds; an input to every output of its block that
/// declares feedthrough from it.
class PortGraphOracle {
 public:
  explicit PortGraphOracle(const RandomDiagramSpec& d) : d_(d) {
    int n = 0;
    for (const auto& b : d.blocks) {
      base_.push_back(n);
      n += static_cast<int>(b.in_sizes.size() + b.out_sizes.size());
    }
    adj_.resize(n);
    for (int b = 0; b < static_cast<int>(d.blocks.size()); ++b) {
      for (int i = 0; i < static_cast<int>(d.blocks[b].in_sizes.size()); ++i) {
        const Wire& w = d.source[b][i];
        adj_[OutVertex(w.block, w.port)].insert(InVertex(b, i));
      }
      for (int j = 0; j < static_cast<int>(d.blocks[b].out_sizes.size()); ++j)
        for (int i : d.blocks[b].feedthrough[j]) adj_[InVertex(b, i)].insert(OutVertex(b, j));
    }
  }
  int InVertex(int b, int i) const { return base_[b] + i; }
  int OutVertex(int b, int j) const { return base_[b] + static_cast<int>(d_.blocks[b].in_sizes.size()) + j; }
  bool HasEdge(int from, int to) const { return adj_[from].count(to) > 0; }

  /// Whether `to` is reachable from `from` through vertices of blocks for
  /// which `inside(block)` holds.
  template <class Inside>
  bool Reaches(int from, int to, Inside&& inside) const {
    std::vector<char> seen(adj_.size(), 0);
    std::vector<int> stack{from};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (v == to) return true;
      if (seen[v]) continue;
      seen[v] = 1;
      for (int w : adj_[v])
        if (inside(BlockOf(w))) stack.push_back(w);
    }
    return false;
  }
  int BlockOf(int v) const {
    return static_cast<int>(std::upper_bound(base_.begin(), base_.end(), v) - base_.begin()) - 1;
  }

  /// Kahn's algorithm: the graph has a cycle iff some vertex is never freed.
  bool HasCycle() const {
    const int n = static_cast<int>(adj_.size());
    std::vector<int> indegree(n, 0);
    for (const auto& out : adj_)
      for (int v : out) ++indegree[v];
    std::vector<int> ready;
    for (int v = 0; v < n; ++v)
      if (indegree[v] == 0) ready.push_back(v);
    int freed = 0;
    while (!ready.empty()) {
      const int v = ready.back();
      ready.pop_back();
      ++freed;
      for (int w : adj_[v])
        if (--indegree[w] == 0) ready.push_back(w);
    }
    return freed != n;
  }

  /// Vertex of a port written "path/b<k>.u<i>" or "path/b<k>.y<j>", or -1.
  int VertexOf(const std::string& token) const {
    const auto dot = token.rfind('.');
    if (dot == std::string::npos || dot + 2 > token.size()) return -1;
    const auto slash = token.rfind('/', dot);
    const std::string leaf = token.substr(slash == std::string::npos ? 0 : slash + 1,
                                          dot - (slash == std::string::npos ? 0 : slash + 1));
    const std::string port = token.substr(dot + 1);
    if (leaf.size() < 2 || leaf[0] != 'b' || port.size() < 2) return -1;
    const int b = std::stoi(leaf.substr(1));
    const int k = std::stoi(port.substr(1));
    if (b < 0 || b >= static_cast<int>(d_.blocks.size())) return -1;
    if (port[0] == 'u' && k < static_cast<int>(d_.blocks[b].in_sizes.size())) return InVertex(b, k);
    if (port[0] == 'y' && k < static_cast<int>(d_.blocks[b].out_sizes.size())) return OutVertex(b, k);
    return -1;
  }

 private:
  const RandomDiagramSpec& d_;
  std::vector<int> base_;
  std::vector<std::set<int>> adj_;
};

// ---- building the described diagram ---------------------------------------

/// Builds the (nested) diagram of `d`; `leaves[b]` is set to block b's leaf.
/// A port that crosses a sub-diagram boundary is exported under the name
/// "b<k>_u<i>" / "b<k>_y<j>" at every level it crosses. Build errors
/// (algebraic loops, possibly inside a sub-diagram) propagate.
class RandomDiagramBuilder {
 public:
  explicit RandomDiagramBuilder(const RandomDiagramSpec& d) : d_(d), leaves_(d.blocks.size(), nullptr) {
    children_.resize(d.groups.size());
    for (int g = 1; g < static_cast<int>(d.groups.size()); ++g) children_[d.groups[g].parent].push_back(g);
  }
  std::unique_ptr<Diagram> Build() {
    groups_.assign(d_.groups.size(), nullptr);
    return BuildGroup(0);
  }
  const std::vector<const LeafSystem*>& leaves() const { return leaves_; }
  /// The built sub-diagram of group g (g >= 1), or nullptr if it holds no
  /// blocks. Owned by the root diagram.
  const Diagram* group(int g) const { return groups_.at(g); }
  /// Whether block b lies in group g's subtree.
  bool InGroup(int g, int b) const { return ChildOf(g, b) != -2; }

 private:
  // The direct child group of `g` that holds block b; -1 if b sits directly
  // in g; -2 if b is not inside g at all.
  int ChildOf(int g, int b) const {
    int h = d_.blocks[b].group;
    if (h == g) return -1;
    while (h != -1 && d_.groups[h].parent != g) h = d_.groups[h].parent;
    return h == -1 ? -2 : h;
  }
  bool SubtreeHasBlocks(int g) const {
    for (int b = 0; b < static_cast<int>(d_.blocks.size()); ++b)
      if (ChildOf(g, b) != -2) return true;
    return false;
  }

  std::unique_ptr<Diagram> BuildGroup(int g) {
    DiagramBuilder builder(g == 0 ? "root" : "g" + std::to_string(g));
    std::map<int, const LeafSystem*> leaf_here;
    std::map<int, const Diagram*> child_here;
    for (int b = 0; b < static_cast<int>(d_.blocks.size()); ++b)
      if (d_.blocks[b].group == g) {
        leaves_[b] = builder.AddSystem(std::make_unique<RandomBlock>(d_.blocks[b], BlockName(b)));
        leaf_here[b] = leaves_[b];
      }
    for (int c : children_[g])
      if (SubtreeHasBlocks(c)) child_here[c] = groups_[c] = builder.AddSystem(BuildGroup(c));

    auto out_port = [&](int a, int j) -> const OutputPort& {
      const int c = ChildOf(g, a);
      if (c == -1) return leaf_here.at(a)->get_output_port(OutputPortIndex(j));
      return child_here.at(c)->get_output_port(BlockName(a) + "_y" + std::to_string(j));
    };
    auto in_port = [&](int b, int i) -> const InputPort& {
      const int c = ChildOf(g, b);
      if (c == -1) return leaf_here.at(b)->get_input_port(InputPortIndex(i));
      return child_here.at(c)->get_input_port(BlockName(b) + "_u" + std::to_string(i));
    };
    std::set<std::pair<int, int>> exported_outputs;
    for (int b = 0; b < static_cast<int>(d_.blocks.size()); ++b)
      for (int i = 0; i < static_cast<int>(d_.blocks[b].in_sizes.size()); ++i) {
        const Wire& w = d_.source[b][i];
        const int ca = ChildOf(g, w.block), cb = ChildOf(g, b);
        if (ca != -2 && cb != -2) {
          if (ca >= 0 && ca == cb) continue;  // wired inside that child
          builder.Connect(out_port(w.block, w.port), in_port(b, i));
        } else if (ca != -2) {
          if (exported_outputs.insert({w.block, w.port}).second)
            builder.ExportOutput(out_port(w.block, w.port), BlockName(w.block) + "_y" + std::to_string(w.port));
        } else if (cb != -2) {
          builder.ExportInput(in_port(b, i), BlockName(b) + "_u" + std::to_string(i));
        }
      }
    return builder.Build();
  }

  const RandomDiagramSpec& d_;
  std::vector<std::vector<int>> children_;
  std::vector<const LeafSystem*> leaves_;
  std::vector<const Diagram*> groups_;
};

// ---- reference evaluation, independent of the framework's schedule -------

/// Deterministic state values for block b (the same in every twin).
inline double StateValue(int b, int r) { return std::sin(1.0 + 0.7 * b + 1.3 * r); }

class ReferenceEvaluator {
 public:
  ReferenceEvaluator(const RandomDiagramSpec& d, double t) : d_(d), t_(t) {
    for (const auto& b : d.blocks) {
      values_.emplace_back();
      for (int n : b.out_sizes) values_.back().emplace_back(Vector::Zero(n));
      done_.emplace_back(b.out_sizes.size(), false);
    }
  }
  /// Output j of block b, by recursion on what it reads (acyclic graphs only).
  const Vector& Output(int b, int j) {
    if (!done_[b][j]) {
      const RandomBlockSpec& s = d_.blocks[b];
      // The block sums its state with Eigen's sum(); do the same so the bits agree.
      const double xs = s.num_states > 0 ? State(b).sum() : 0.0;
      Vector& y = values_[b][j];
      RandomBlockOutput(s, j, [&](int i) { return InputSum(b, i); }, xs, t_, y);
      done_[b][j] = true;
    }
    return values_[b][j];
  }
  Vector Derivative(int b) {
    const RandomBlockSpec& s = d_.blocks[b];
    Vector xdot(s.num_states);
    const Vector x = State(b);
    RandomBlockDerivative(s, [&](int i) { return InputSum(b, i); }, x, xdot);
    return xdot;
  }
  Vector State(int b) const {
    Vector x(d_.blocks[b].num_states);
    for (int r = 0; r < x.size(); ++r) x(r) = StateValue(b, r);
    return x;
  }

 private:
  double InputSum(int b, int i) {
    const Wire& w = d_.source[b][i];
    return Output(w.block, w.port).sum();
  }
  const RandomDiagramSpec& d_;
  double t_;
  std::vector<std::vector<Vector>> values_;
  std::vector<std::vector<bool>> done_;
};

}  // namespace blockwork::test
