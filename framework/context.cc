#include <blockwork/framework/context.h>

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/limits.h>

namespace blockwork {

using internal::DiagramAccess;
using internal::LeafSystemAccess;
using internal::PortAccess;

Context::Context(const System* system) : system_(system) {}
Context::~Context() = default;

namespace {
// Summed in 64 bits: the caps are checked on the sums before anything is allocated.
struct Totals {
  long long xc = 0, xd = 0, params = 0, outputs = 0, abstract = 0, caches = 0, witnesses = 0;
  long long entries() const { return xc + xd + params + outputs; }
};

Totals Count(const std::vector<const LeafSystem*>& leaves) {
  Totals t;
  for (const LeafSystem* leaf : leaves) {
    t.xc += leaf->num_continuous_states();
    t.xd += leaf->num_discrete_states();
    for (int p = 0; p < leaf->num_numeric_parameters(); ++p)
      t.params += LeafSystemAccess::default_parameter(*leaf, p).size();
    for (int j = 0; j < leaf->num_output_ports(); ++j) {
      const OutputPort& port = leaf->get_output_port(OutputPortIndex(j));
      if (!PortAccess::is_view(port)) t.outputs += port.size();
    }
    t.abstract += static_cast<long long>(LeafSystemAccess::abstract_state_models(*leaf).size());
    t.caches += leaf->num_cache_entries();
    t.witnesses += static_cast<long long>(leaf->witness_functions().size());
  }
  return t;
}
}  // namespace

namespace {
void CheckTotals(const Totals& t, const std::string& who, const char* caller) {
  if (t.entries() > limits::kMaxContextEntries)
    throw Error(std::string(caller) + ": system '" + who + "' needs " + std::to_string(t.entries()) +
                " numbers in a context (" + std::to_string(t.xc) + " continuous states, " + std::to_string(t.xd) +
                " discrete states, " + std::to_string(t.params) + " parameters, " + std::to_string(t.outputs) +
                " outputs), more than the limit of " + std::to_string(limits::kMaxContextEntries) +
                " (limits::kMaxContextEntries)");
  if (t.witnesses > limits::kMaxWitnesses)
    throw Error(std::string(caller) + ": system '" + who + "' has " + std::to_string(t.witnesses) +
                " witness functions, more than the limit of " + std::to_string(limits::kMaxWitnesses) +
                " (limits::kMaxWitnesses)");
}
}  // namespace

void internal::ContextAccess::CheckSize(const std::vector<const LeafSystem*>& leaves, const std::string& who,
                                        const char* caller) {
  CheckTotals(Count(leaves), who, caller);
}

long long internal::ContextAccess::Entries(const std::vector<const LeafSystem*>& leaves) {
  return Count(leaves).entries();
}

long long internal::ContextAccess::Witnesses(const std::vector<const LeafSystem*>& leaves) {
  return Count(leaves).witnesses;
}

std::unique_ptr<Context> internal::ContextAccess::CreateFor(const System& root) {
  const auto& leaves = root.leaves();
  const Totals totals = Count(leaves);
  CheckTotals(totals, root.path_name(), "CreateDefaultContext");
  std::unique_ptr<Context> ctx(new Context(&root));
  ctx->root_ = ctx.get();
  ctx->owned_storage_ = std::make_unique<Storage>();
  Storage& s = *ctx->owned_storage_;
  ctx->storage_ = &s;
  s.xc = Vector::Zero(totals.xc);
  s.xd = Vector::Zero(totals.xd);
  s.params = Vector::Zero(totals.params);
  s.outputs = Vector::Zero(totals.outputs);
  s.abstract.reserve(totals.abstract);
  s.caches.reserve(totals.caches);
  s.fixed.resize(root.num_input_ports());
  s.fixed_set.assign(root.num_input_ports(), false);
  for (int i = 0; i < root.num_input_ports(); ++i)
    s.fixed[i] = Vector::Zero(root.get_input_port(InputPortIndex(i)).size());

  // Lay out each leaf's segments; for a lone leaf the root is the leaf context.
  int xc = 0, xd = 0, par = 0, out = 0;
  std::vector<Context*> leaf_ctx;
  for (const LeafSystem* leaf : leaves) {
    Context* c = ctx.get();
    if (root.is_diagram()) {
      ctx->leaves_.emplace_back(new Context(leaf));
      c = ctx->leaves_.back().get();
      c->root_ = ctx.get();
      c->storage_ = &s;
    }
    leaf_ctx.push_back(c);
    c->time_ = &s.time;
    c->params_ = s.params.data();
    c->xc_size_ = leaf->num_continuous_states();
    c->xc_ = s.xc.data() + xc;
    if (c->xc_size_ > 0) s.xc.segment(xc, c->xc_size_) = LeafSystemAccess::default_continuous_state(*leaf);
    xc += c->xc_size_;
    c->xd_size_ = leaf->num_discrete_states();
    c->xd_ = s.xd.data() + xd;
    if (c->xd_size_ > 0) s.xd.segment(xd, c->xd_size_) = LeafSystemAccess::default_discrete_state(*leaf);
    xd += c->xd_size_;
    for (int p = 0; p < leaf->num_numeric_parameters(); ++p) {
      const Vector& value = LeafSystemAccess::default_parameter(*leaf, p);
      const int n = static_cast<int>(value.size());
      c->param_offsets_.push_back(par);
      c->param_sizes_.push_back(n);
      if (n > 0) s.params.segment(par, n) = value;
      par += n;
    }
    c->abstract_offset_ = static_cast<int>(s.abstract.size());
    for (const auto& model : LeafSystemAccess::abstract_state_models(*leaf)) s.abstract.push_back(model);
    for (const LeafSystemAccess::CacheEntry& e : LeafSystemAccess::cache_entries(*leaf)) {
      s.caches.push_back(e.model);
      c->caches_.push_back({e.value_in(s.caches.back()), e.type});
    }
    for (int j = 0; j < leaf->num_output_ports(); ++j) {
      const OutputPort& port = leaf->get_output_port(OutputPortIndex(j));
      const int n = port.size();
      c->output_sizes_.push_back(n);
      if (PortAccess::is_state_view(port)) {  // the port is a view of the state
        c->outputs_.push_back(c->xc_ + PortAccess::state_offset(port));
      } else if (PortAccess::is_parameter_view(port)) {  // ... or of a parameter
        c->outputs_.push_back(s.params.data() + c->param_offsets_[PortAccess::parameter_view(port)]);
      } else if (PortAccess::is_cache_view(port)) {  // ... or of a member of a cache entry's value
        char* value = static_cast<char*>(c->caches_[PortAccess::cache_view(port)].value);
        c->outputs_.push_back(reinterpret_cast<double*>(value + PortAccess::cache_view_offset(port)));
      } else {
        c->outputs_.push_back(s.outputs.data() + out);
        out += n;
      }
    }
    c->inputs_.assign(leaf->num_input_ports(), nullptr);
    for (int i = 0; i < leaf->num_input_ports(); ++i)
      c->input_sizes_.push_back(leaf->get_input_port(InputPortIndex(i)).size());
  }

  if (root.is_diagram()) {
    const auto& diagram = static_cast<const Diagram&>(root);
    ctx->time_ = &s.time;
    ctx->params_ = s.params.data();
    ctx->xc_ = s.xc.data();
    ctx->xc_size_ = static_cast<int>(totals.xc);
    ctx->xd_ = s.xd.data();
    ctx->xd_size_ = static_cast<int>(totals.xd);
    // Leaf inputs point at the connected output buffers; exported ones stay
    // unset until the root's input is fixed.
    for (size_t k = 0; k < leaves.size(); ++k) {
      for (int i = 0; i < leaves[k]->num_input_ports(); ++i) {
        const DiagramAccess::FlatPort& src = DiagramAccess::flat_input_source(diagram, static_cast<int>(k), i);
        if (src.leaf >= 0) leaf_ctx[k]->inputs_[i] = leaf_ctx[src.leaf]->outputs_[src.port];
      }
    }
    ctx->inputs_.assign(root.num_input_ports(), nullptr);
    for (int i = 0; i < root.num_input_ports(); ++i)
      ctx->input_sizes_.push_back(root.get_input_port(InputPortIndex(i)).size());
    for (int j = 0; j < root.num_output_ports(); ++j) {
      const DiagramAccess::FlatPort& src = DiagramAccess::flat_exported_output_source(diagram, OutputPortIndex(j));
      ctx->outputs_.push_back(leaf_ctx[src.leaf]->outputs_[src.port]);
      ctx->output_sizes_.push_back(root.get_output_port(OutputPortIndex(j)).size());
    }
  }
  return ctx;
}

void Context::ThrowBadParameter(ParameterIndex index) const {
  throw Error("numeric_parameter: system '" + system_->path_name() + "' has no parameter with index " +
              std::to_string(int(index)));
}

void Context::ThrowBadCache(CacheIndex index) const {
  const int n = static_cast<int>(caches_.size());
  if (index < 0 || index >= n)
    throw Error("cache: system '" + system_->path_name() + "' has no cache entry with index " +
                std::to_string(int(index)) + " (it has " + std::to_string(n) + ")");
  throw Error("cache: cache entry '" + LeafSystemAccess::cache_entries(static_cast<const LeafSystem&>(*system_))[index].name +
              "' of system '" + system_->path_name() + "' was read as a different type than it was declared with");
}

VectorMap Context::get_mutable_numeric_parameter(ParameterIndex index) {
  numeric_parameter(index);  // validates
  return VectorMap(params_ + param_offsets_[index], param_sizes_[index]);
}

std::any& Context::abstract_slot(AbstractStateIndex index) const {
  const int k = abstract_offset_ + index;
  if (system_->is_diagram() || index < 0 ||
      index >= static_cast<int>(LeafSystemAccess::abstract_state_models(static_cast<const LeafSystem&>(*system_)).size()))
    throw Error("abstract state: system '" + system_->path_name() + "' has no abstract state with index " +
                std::to_string(int(index)));
  return storage_->abstract[k];
}

void Context::ThrowBadAbstractType(AbstractStateIndex index) const {
  throw Error("abstract state: abstract state " + std::to_string(int(index)) + " of system '" +
              system_->path_name() + "' holds a different type than the one it was read as");
}

void Context::ThrowBadInput(InputPortIndex index) const {
  throw Error("input: system '" + system_->path_name() + "' has no input port with index " +
              std::to_string(int(index)) + " (it has " + std::to_string(inputs_.size()) + ")");
}

void Context::ThrowUnconnectedInput(InputPortIndex index) const {
  throw Error("input port '" + system_->get_input_port(index).name() + "' of system '" + system_->path_name() +
              "' is not connected and has no fixed value (use FixInputPortValue)");
}

void Context::FixInputPortValue(InputPortIndex index, const Vector& value) {
  if (!is_root())
    throw Error("FixInputPortValue: the context of '" + system_->path_name() +
                "' belongs to a diagram; fix inputs on the diagram's root context");
  const InputPort& port = system_->get_input_port(index);
  if (value.size() != port.size())
    throw Error("FixInputPortValue: input port '" + port.name() + "' of system '" + system_->name() +
                "' has size " + std::to_string(port.size()) + ", but the value has size " +
                std::to_string(value.size()));
  Storage& s = *storage_;
  s.fixed[index] = value;
  s.fixed_set[index] = true;
  const double* p = s.fixed[index].data();
  inputs_[index] = p;
  if (system_->is_diagram()) {
    const auto& diagram = static_cast<const Diagram&>(*system_);
    for (const DiagramAccess::FlatPort& t : DiagramAccess::flat_exported_input_targets(diagram, index))
      leaves_[t.leaf]->inputs_[t.port] = p;
  }
}

void Context::FixInputPortValue(const std::string& port_name, const Vector& value) {
  FixInputPortValue(system_->get_input_port(port_name).index(), value);
}

const Context& Context::GetSubsystemContext(const System& leaf) const {
  if (!is_root())
    throw Error("GetSubsystemContext: call it on the root context, not on the context of '" +
                system_->path_name() + "'");
  if (&leaf == system_ && !system_->is_diagram()) return *this;
  if (system_->is_diagram()) {
    const int k = DiagramAccess::leaf_index(static_cast<const Diagram&>(*system_), leaf);
    if (k >= 0) return *leaves_[k];
    if (leaf.is_diagram())
      throw Error("GetSubsystemContext: '" + leaf.path_name() +
                  "' is a diagram; only the contexts of leaf blocks can be retrieved");
  }
  throw Error("GetSubsystemContext: system '" + leaf.path_name() + "' is not part of system '" +
              system_->path_name() + "'");
}

Context& Context::GetMutableSubsystemContext(const System& leaf) {
  return const_cast<Context&>(static_cast<const Context*>(this)->GetSubsystemContext(leaf));
}

void Context::SetFrom(const Context& other) {
  if (!is_root() || !other.is_root() || other.system_ != system_)
    throw Error("SetFrom: both contexts must be root contexts of the same system ('" + system_->path_name() +
                "' vs '" + other.system_->path_name() + "')");
  const Storage& o = *other.storage_;
  Storage& s = *storage_;
  s.time = o.time;
  s.xc = o.xc;
  s.xd = o.xd;
  s.params = o.params;
  s.abstract = o.abstract;
  for (size_t i = 0; i < o.fixed.size(); ++i)
    if (o.fixed_set[i]) FixInputPortValue(InputPortIndex(static_cast<int>(i)), o.fixed[i]);
}

std::unique_ptr<Context> Context::Clone() const {
  if (!is_root()) throw Error("Clone: only a root context can be cloned ('" + system_->path_name() + "')");
  auto copy = system_->CreateDefaultContext();
  copy->SetFrom(*this);
  return copy;
}

}  // namespace blockwork
