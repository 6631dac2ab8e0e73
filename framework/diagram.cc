#include <blockwork/framework/diagram.h>

#include <blockwork/framework/context.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/limits.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/depth_first_search.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/topological_sort.hpp>

#include <algorithm>
#include <sstream>

namespace blockwork {

using internal::ContextAccess;
using internal::LeafSystemAccess;
using internal::PortAccess;
using internal::SystemAccess;

namespace {
// Bidirectional: the evaluation subsets follow the edges backwards. The
// graph's edge list is a vector (EdgeListS = vecS) rather than Boost's
// default list: one allocation per edge was a tenth of building a diagram.
using PortGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, boost::no_property,
                                        boost::no_property, boost::no_property, boost::vecS>;
using Vertex = boost::graph_traits<PortGraph>::vertex_descriptor;
using Edge = boost::graph_traits<PortGraph>::edge_descriptor;

// Records the first back edge of a depth-first search and the tree
// predecessors, so that the cycle it closes can be read off.
struct CycleFinder : public boost::default_dfs_visitor {
  CycleFinder(std::vector<Vertex>* pred, bool* found, Vertex* from, Vertex* to)
      : pred_(pred), found_(found), from_(from), to_(to) {}
  void tree_edge(Edge e, const PortGraph& g) const { (*pred_)[boost::target(e, g)] = boost::source(e, g); }
  void back_edge(Edge e, const PortGraph& g) const {
    if (*found_) return;
    *found_ = true;
    *from_ = boost::source(e, g);
    *to_ = boost::target(e, g);
  }
  std::vector<Vertex>* pred_;
  bool* found_;
  Vertex* from_;
  Vertex* to_;
};

// Marks every vertex a depth-first search reaches from `seeds` in `g` (the
// port graph, or its reverse to find what the seeds depend on).
template <class Graph>
std::vector<char> Reachable(const Graph& g, const std::vector<Vertex>& seeds) {
  struct Marker : public boost::default_dfs_visitor {
    std::vector<char>* seen;
    void discover_vertex(Vertex v, const Graph&) const { (*seen)[v] = 1; }
  };
  std::vector<char> seen(boost::num_vertices(g), 0);
  std::vector<boost::default_color_type> color(boost::num_vertices(g), boost::white_color);
  auto color_map = boost::make_iterator_property_map(color.begin(), boost::get(boost::vertex_index, g));
  Marker marker;
  marker.seen = &seen;
  for (Vertex s : seeds)
    if (!seen[s]) boost::depth_first_visit(g, s, marker, color_map);
  return seen;
}
}  // namespace

Diagram::Diagram(std::string name, Blueprint blueprint) : System(std::move(name)) {
  for (const auto& child : blueprint.systems)
    if (child->is_diagram()) depth_ = std::max(depth_, static_cast<const Diagram&>(*child).depth_ + 1);
  if (depth_ > limits::kMaxDiagramDepth)
    throw Error("Build: diagram '" + this->name() + "' would nest diagrams " + std::to_string(depth_) +
                " levels deep, more than the limit of " + std::to_string(limits::kMaxDiagramDepth) +
                " (limits::kMaxDiagramDepth)");
  {  // the size cap, in 64 bits, before Flatten sums offsets in int
    std::vector<const LeafSystem*> leaves;
    for (const auto& child : blueprint.systems) leaves.insert(leaves.end(), child->leaves().begin(), child->leaves().end());
    ContextAccess::CheckSize(leaves, this->name(), "Build");
  }
  children_ = std::move(blueprint.systems);
  connections_ = std::move(blueprint.connections);
  exported_inputs_ = std::move(blueprint.exported_inputs);
  exported_outputs_ = std::move(blueprint.exported_outputs);
  for (auto& child : children_) SystemAccess::set_parent(*child, this);
  for (const auto& e : exported_inputs_) SystemAccess::AddInputPort(*this, e.name, e.targets.front()->size());
  Flatten();
  ComputeSchedule();
}

Diagram::~Diagram() = default;

std::unique_ptr<Context> Diagram::CreateDefaultContext() const {
  std::unique_ptr<Context> ctx = ContextAccess::CreateFor(*this);
  // Resolve the schedule to this context's buffers once (Context::Storage::OutputStep).
  ContextAccess::Storage& s = ContextAccess::storage(*ctx);
  s.output_plan.reserve(evaluation_order_.size());
  for (const EvalNode& e : evaluation_order_) {
    const LeafSystem* leaf = leaves()[e.leaf];
    const Context& c = ContextAccess::leaf_context(*ctx, e.leaf);
    ContextAccess::Storage::OutputStep step{};
    if (e.cache >= 0) {
      step = {nullptr, leaf, nullptr, &LeafSystemAccess::cache_entries(*leaf)[e.cache].calc, &c, nullptr, 0,
              ContextAccess::cache_value(c, e.cache)};
    } else {
      const OutputPort& port = leaf->get_output_port(OutputPortIndex(e.port));
      VectorMap buffer = ContextAccess::mutable_output_buffer(c, OutputPortIndex(e.port));
      step = {PortAccess::member_calc(port), leaf, &PortAccess::calc(port), nullptr, &c, buffer.data(),
              static_cast<int>(buffer.size()), nullptr};
    }
    s.output_plan.push_back(step);
    (e.for_derivatives ? s.derivative_output_plan : s.other_output_plan).push_back(step);
    if (e.for_witnesses) s.witness_output_plan.push_back(step);
  }
  s.derivative_plan.reserve(stateful_leaves_.size());
  for (int k : stateful_leaves_)
    s.derivative_plan.push_back({leaves()[k], &ContextAccess::leaf_context(*ctx, k), xc_offsets_[k],
                                 leaves()[k]->num_continuous_states()});
  return ctx;
}

void Diagram::Flatten() {
  // Leaves of every child, in child order; remember each child's first leaf.
  std::vector<const LeafSystem*>& leaves_ = SystemAccess::mutable_leaves(*this);
  for (const auto& child : children_) {
    first_leaf_[child.get()] = static_cast<int>(leaves_.size());
    if (child->is_diagram())
      for (const auto& [system, k] : static_cast<const Diagram&>(*child).first_leaf_)
        first_leaf_[system] = k + static_cast<int>(leaves_.size());
    for (const LeafSystem* leaf : child->leaves()) leaves_.push_back(leaf);
  }
  int n_inputs = 0;
  for (size_t k = 0; k < leaves_.size(); ++k) {
    leaf_index_[leaves_[k]] = static_cast<int>(k);
    leaf_input_offset_.push_back(n_inputs);
    n_inputs += leaves_[k]->num_input_ports();
  }
  input_sources_.assign(n_inputs, FlatPort{-2, -1});

  auto resolve_output = [&](const OutputPort& port) {
    const int off = first_leaf_.at(&port.system());
    if (!port.system().is_diagram()) return FlatPort{off, int(port.index())};
    const FlatPort s = static_cast<const Diagram&>(port.system()).flat_exported_outputs_.at(port.index());
    return FlatPort{s.leaf + off, s.port};
  };
  auto resolve_input = [&](const InputPort& port) {
    const int off = first_leaf_.at(&port.system());
    if (!port.system().is_diagram()) return std::vector<FlatPort>{{off, int(port.index())}};
    std::vector<FlatPort> targets;
    for (const FlatPort& t : static_cast<const Diagram&>(port.system()).flat_exported_inputs_.at(port.index()))
      targets.push_back({t.leaf + off, t.port});
    return targets;
  };

  // Wiring inside nested diagrams, shifted to this diagram's flat indices.
  for (const auto& child : children_) {
    if (!child->is_diagram()) continue;
    const auto& d = static_cast<const Diagram&>(*child);
    const int off = first_leaf_.at(child.get());
    for (int l = 0; l < static_cast<int>(d.leaves().size()); ++l)
      for (int i = 0; i < d.leaves()[l]->num_input_ports(); ++i) {
        const FlatPort& s = d.flat_input_source(l, i);
        if (s.leaf >= 0) input_sources_[leaf_input_offset_[l + off] + i] = {s.leaf + off, s.port};
      }
  }
  for (const Connection& c : connections_) {
    const FlatPort src = resolve_output(*c.from);
    for (const FlatPort& t : resolve_input(*c.to)) input_sources_[leaf_input_offset_[t.leaf] + t.port] = src;
  }
  for (size_t k = 0; k < exported_inputs_.size(); ++k) {
    flat_exported_inputs_.emplace_back();
    for (const InputPort* target : exported_inputs_[k].targets)
      for (const FlatPort& t : resolve_input(*target)) {
        input_sources_[leaf_input_offset_[t.leaf] + t.port] = {-1, static_cast<int>(k)};
        flat_exported_inputs_.back().push_back(t);
      }
  }
  for (const auto& e : exported_outputs_) flat_exported_outputs_.push_back(resolve_output(*e.source));

  int xc = 0, xd = 0;
  for (size_t k = 0; k < leaves_.size(); ++k) {
    xc_offsets_.push_back(xc);
    xd_offsets_.push_back(xd);
    if (leaves_[k]->num_continuous_states() > 0) stateful_leaves_.push_back(static_cast<int>(k));
    xc += leaves_[k]->num_continuous_states();
    xd += leaves_[k]->num_discrete_states();
  }
  SystemAccess::set_num_continuous_states(*this, xc);
  SystemAccess::set_num_discrete_states(*this, xd);
}

void Diagram::ComputeSchedule() {
  // Port graph: one vertex per leaf input port, output port and cache entry.
  // Edges run from an output to each input it feeds, from an input to each
  // output of the same leaf that reads it directly (declared feedthrough,
  // which includes what its cache entries read), from an input to each cache
  // entry that reads it, and from a cache entry to the cache entries and
  // outputs that read it.
  const std::vector<const LeafSystem*>& leaves_ = leaves();
  const int n_leaves = static_cast<int>(leaves_.size());
  std::vector<int> base(n_leaves + 1, 0);
  for (int k = 0; k < n_leaves; ++k)
    base[k + 1] = base[k] + leaves_[k]->num_input_ports() + leaves_[k]->num_output_ports() +
                  leaves_[k]->num_cache_entries();
  auto in_v = [&](int k, int i) { return static_cast<Vertex>(base[k] + i); };
  auto out_v = [&](int k, int j) { return static_cast<Vertex>(base[k] + leaves_[k]->num_input_ports() + j); };
  auto cache_v = [&](int k, int c) {
    return static_cast<Vertex>(base[k] + leaves_[k]->num_input_ports() + leaves_[k]->num_output_ports() + c);
  };
  // The inverse: which leaf a vertex belongs to, and what it is there.
  struct Located {
    int leaf, input = -1, output = -1, cache = -1;
  };
  auto locate = [&](Vertex v) {
    const int k = static_cast<int>(std::upper_bound(base.begin(), base.end(), static_cast<int>(v)) - base.begin()) - 1;
    const int local = static_cast<int>(v) - base[k];
    const int nin = leaves_[k]->num_input_ports();
    const int nout = leaves_[k]->num_output_ports();
    Located l{k};
    if (local < nin) l.input = local;
    else if (local < nin + nout) l.output = local - nin;
    else l.cache = local - nin - nout;
    return l;
  };
  PortGraph g(base[n_leaves]);
  for (int k = 0; k < n_leaves; ++k) {
    const LeafSystem& leaf = *leaves_[k];
    for (int i = 0; i < leaf.num_input_ports(); ++i) {
      const FlatPort& s = flat_input_source(k, i);
      if (s.leaf >= 0) boost::add_edge(out_v(s.leaf, s.port), in_v(k, i), g);
    }
    for (int j = 0; j < leaf.num_output_ports(); ++j) {
      const OutputPort& port = leaf.get_output_port(OutputPortIndex(j));
      for (InputPortIndex i : port.feedthrough()) boost::add_edge(in_v(k, i), out_v(k, j), g);
      for (CacheIndex c : PortAccess::caches(port)) boost::add_edge(cache_v(k, c), out_v(k, j), g);
    }
    const auto& caches = LeafSystemAccess::cache_entries(leaf);
    for (int c = 0; c < static_cast<int>(caches.size()); ++c) {
      for (InputPortIndex i : caches[c].inputs) boost::add_edge(in_v(k, i), cache_v(k, c), g);
      for (CacheIndex p : caches[c].caches) boost::add_edge(cache_v(k, p), cache_v(k, c), g);
    }
  }

  // Names relative to this diagram: "ctrl.u0", "plant/arm.u".
  auto leaf_name = [&](int k) {
    std::string full = leaves_[k]->path_name();
    const std::string prefix = path_name() + "/";
    return full.compare(0, prefix.size(), prefix) == 0 ? full.substr(prefix.size()) : full;
  };
  auto vertex_name = [&](Vertex v) {
    const Located l = locate(v);
    const LeafSystem& leaf = *leaves_[l.leaf];
    const std::string port = l.input >= 0    ? leaf.get_input_port(InputPortIndex(l.input)).name()
                             : l.output >= 0 ? leaf.get_output_port(OutputPortIndex(l.output)).name()
                                             : "(cache entry '" + LeafSystemAccess::cache_entries(leaf)[l.cache].name + "')";
    return leaf_name(l.leaf) + "." + port;
  };

  std::vector<Vertex> pred(boost::num_vertices(g));
  bool found = false;
  Vertex from = 0, to = 0;
  boost::depth_first_search(g, boost::visitor(CycleFinder(&pred, &found, &from, &to)));
  if (found) {
    // The back edge from -> to closes the cycle to -> ... -> from -> to.
    std::vector<Vertex> cycle{from};
    for (Vertex v = from; v != to;) cycle.push_back(v = pred[v]);
    std::reverse(cycle.begin(), cycle.end());
    std::ostringstream os;
    os << "Build: diagram '" << name() << "' has an algebraic loop: ";
    constexpr std::size_t kShown = 40;  // a loop through 10,000 blocks must not make a 200 KB message
    for (std::size_t k = 0; k < cycle.size(); ++k) {
      if (cycle.size() > kShown + 1 && k == kShown - 1) {
        os << "... (" << cycle.size() - kShown << " more) ... -> ";
        k = cycle.size() - 1;
      }
      os << vertex_name(cycle[k]) << " -> ";
    }
    os << vertex_name(cycle.front())
       << ". Every output on this path reads an input directly; break the loop with a block that has "
          "state, or check whether a block declares more feedthrough than it uses.";
    throw Error(os.str());
  }

  std::vector<Vertex> order;
  boost::topological_sort(g, std::back_inserter(order));
  std::reverse(order.begin(), order.end());
  std::vector<int> position(order.size());
  for (size_t p = 0; p < order.size(); ++p) position[order[p]] = static_cast<int>(p);
  for (Vertex v : order) {
    const Located l = locate(v);
    if (l.cache >= 0) {
      evaluation_order_.push_back({l.leaf, -1, l.cache, false, false});
    } else if (l.output >= 0 && !PortAccess::is_view(leaves_[l.leaf]->get_output_port(OutputPortIndex(l.output)))) {
      schedule_.push_back({l.leaf, l.output});
      evaluation_order_.push_back({l.leaf, l.output, -1, false, false});
    }
  }

  // What the derivatives need: every vertex upstream of a stateful leaf's
  // inputs and cache entries (its DoCalcTimeDerivatives may read any of
  // them). What the witness guards need: what each guard declares it reads,
  // or else the same for its leaf, and that leaf's own outputs.
  const auto reversed = boost::make_reverse_graph(g);
  auto add_leaf = [&](int k, bool with_outputs, std::vector<Vertex>* seeds) {
    const LeafSystem& leaf = *leaves_[k];
    for (int i = 0; i < leaf.num_input_ports(); ++i) seeds->push_back(in_v(k, i));
    for (int c = 0; c < leaf.num_cache_entries(); ++c) seeds->push_back(cache_v(k, c));
    if (with_outputs)
      for (int j = 0; j < leaf.num_output_ports(); ++j) seeds->push_back(out_v(k, j));
  };
  std::vector<Vertex> derivative_seeds, witness_seeds;
  for (int k = 0; k < n_leaves; ++k) {
    const LeafSystem& leaf = *leaves_[k];
    if (leaf.num_continuous_states() > 0) add_leaf(k, false, &derivative_seeds);
    for (const LeafSystem::WitnessDeclaration& w : leaf.witness_functions()) {
      if (!w.reads_declared) {
        add_leaf(k, true, &witness_seeds);
        continue;
      }
      for (InputPortIndex i : w.inputs) witness_seeds.push_back(in_v(k, i));
      for (CacheIndex c : w.caches) witness_seeds.push_back(cache_v(k, c));
    }
  }
  const std::vector<char> for_derivatives = Reachable(reversed, derivative_seeds);
  const std::vector<char> for_witnesses = Reachable(reversed, witness_seeds);
  for (EvalNode& e : evaluation_order_) {
    const Vertex v = e.cache >= 0 ? cache_v(e.leaf, e.cache) : out_v(e.leaf, e.port);
    e.for_derivatives = for_derivatives[v] != 0;
    e.for_witnesses = for_witnesses[v] != 0;
  }

  // Initialization order: a leaf after the ports it reads.
  std::vector<std::pair<int, int>> keyed;
  for (int k = 0; k < n_leaves; ++k) {
    int key = -1;
    for (int i = 0; i < leaves_[k]->num_input_ports(); ++i) key = std::max(key, position[in_v(k, i)]);
    keyed.push_back({key, k});
  }
  std::stable_sort(keyed.begin(), keyed.end());
  for (const auto& kk : keyed) init_order_.push_back(kk.second);

  // Feedthrough of the exported outputs: which exported inputs reach them.
  std::vector<std::vector<InputPortIndex>> ft(exported_outputs_.size());
  for (size_t e = 0; e < flat_exported_inputs_.size(); ++e) {
    std::vector<Vertex> seeds;
    for (const FlatPort& t : flat_exported_inputs_[e]) seeds.push_back(in_v(t.leaf, t.port));
    const std::vector<char> seen = Reachable(g, seeds);
    for (size_t j = 0; j < flat_exported_outputs_.size(); ++j)
      if (seen[out_v(flat_exported_outputs_[j].leaf, flat_exported_outputs_[j].port)])
        ft[j].emplace_back(static_cast<int>(e));
  }
  for (size_t j = 0; j < exported_outputs_.size(); ++j)
    SystemAccess::AddOutputPort(*this, exported_outputs_[j].name, exported_outputs_[j].source->size(), ft[j], nullptr);
}

namespace {
// One evaluation plan of a root context (Context::Storage::OutputStep).
void Run(const std::vector<ContextAccess::Storage::OutputStep>& plan) {
  for (const ContextAccess::Storage::OutputStep& s : plan) {
    if (s.member != nullptr) (s.leaf->*s.member)(*s.context, VectorMap(s.buffer, s.size));
    else if (s.calc != nullptr) (*s.calc)(*s.context, VectorMap(s.buffer, s.size));
    else (*s.cache_calc)(*s.context, s.value);
  }
}
}  // namespace

void Diagram::DoCalcAllOutputs(const Context& context) const { Run(ContextAccess::storage(context).output_plan); }

void Diagram::DoCalcOutputsNotNeededByDerivatives(const Context& context) const {
  Run(ContextAccess::storage(context).other_output_plan);
}

void Diagram::DoCalcOutputsNeededByWitnesses(const Context& context) const {
  Run(ContextAccess::storage(context).witness_output_plan);
}

void Diagram::DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const {
  DoCalcAllOutputs(context);
  out = ContextAccess::output_buffer(context, index);
}

void Diagram::DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const {
  const ContextAccess::Storage& s = ContextAccess::storage(context);
  Run(s.derivative_output_plan);  // only what the derivatives read, directly or not
  for (const ContextAccess::Storage::DerivativeStep& d : s.derivative_plan)
    LeafSystemAccess::DoCalcTimeDerivatives(*d.leaf, *d.context, VectorMap(derivatives.data() + d.offset, d.size));
}

int Diagram::leaf_index(const System& leaf) const {
  auto it = leaf_index_.find(&leaf);
  return it == leaf_index_.end() ? -1 : it->second;
}

const System& Diagram::subsystem(int i) const {
  if (i < 0 || i >= num_subsystems())
    throw Error("subsystem: diagram '" + path_name() + "' has no subsystem with index " + std::to_string(i) +
                " (it has " + std::to_string(num_subsystems()) + ")");
  return *children_[i];
}

int Diagram::first_leaf_of(const System& system, const char* caller) const {
  const auto it = first_leaf_.find(&system);
  if (it == first_leaf_.end())
    throw Error(std::string(caller) + ": system '" + system.path_name() + "' is not part of diagram '" +
                path_name() + "'");
  return it->second;
}

int Diagram::continuous_state_offset(const System& system) const {
  const int k = first_leaf_of(system, "continuous_state_offset");
  return k < static_cast<int>(xc_offsets_.size()) ? xc_offsets_[k] : num_continuous_states();
}

int Diagram::discrete_state_offset(const System& system) const {
  const int k = first_leaf_of(system, "discrete_state_offset");
  return k < static_cast<int>(xd_offsets_.size()) ? xd_offsets_[k] : num_discrete_states();
}

const System& Diagram::GetSubsystemByName(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& c : children_) {
    if (c->name() == name) return *c;
    names.push_back(c->name());
  }
  throw Error("GetSubsystemByName: diagram '" + this->name() + "' has no subsystem '" + name +
              "'; valid subsystems: " + QuoteList(names));
}

const System* Diagram::FindSystemByPath(const std::string& path) const {
  const Diagram* d = this;
  for (std::size_t begin = 0;;) {
    const std::size_t slash = std::min(path.find('/', begin), path.size());
    const std::string name = path.substr(begin, slash - begin);
    const System* child = nullptr;
    for (const auto& c : d->children_)
      if (c->name() == name) child = c.get();
    if (child == nullptr || slash == path.size()) return child;
    if (!child->is_diagram()) return nullptr;
    d = static_cast<const Diagram*>(child);
    begin = slash + 1;
  }
}

const System& Diagram::GetSystemByPath(const std::string& path) const {
  const auto slash = path.find('/');
  const System& head = GetSubsystemByName(path.substr(0, slash));
  if (slash == std::string::npos) return head;
  if (!head.is_diagram())
    throw Error("GetSystemByPath: '" + head.name() + "' in diagram '" + name() + "' is a leaf, not a diagram");
  return static_cast<const Diagram&>(head).GetSystemByPath(path.substr(slash + 1));
}

}  // namespace blockwork
