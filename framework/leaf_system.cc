#include <blockwork/framework/leaf_system.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/limits.h>

#include <algorithm>
#include <cmath>

namespace blockwork {

using internal::PortAccess;
using internal::SystemAccess;

LeafSystem::LeafSystem(std::string name) : System(std::move(name)) {
  SystemAccess::mutable_leaves(*this).push_back(this);
}

LeafSystem::~LeafSystem() = default;

std::unique_ptr<Context> LeafSystem::CreateDefaultContext() const { return internal::ContextAccess::CreateFor(*this); }

InputPortIndex LeafSystem::DeclareInputPort(std::string name, int size) {
  if (name.empty()) name = "u" + std::to_string(num_input_ports());
  return SystemAccess::AddInputPort(*this, std::move(name), size);
}

std::string LeafSystem::OutputPortName(std::string name) const {
  return name.empty() ? "y" + std::to_string(num_output_ports()) : name;
}

namespace {
void AddUnique(std::vector<InputPortIndex>* v, InputPortIndex i) {
  if (std::find(v->begin(), v->end(), i) == v->end()) v->push_back(i);
}
}  // namespace

std::vector<InputPortIndex> LeafSystem::ResolveFeedthrough(const char* caller, const std::string& what,
                                                           const Feedthrough& feedthrough) const {
  std::vector<InputPortIndex> inputs;
  if (feedthrough.all()) {
    for (int i = 0; i < num_input_ports(); ++i) inputs.emplace_back(i);
    return inputs;
  }
  for (InputPortIndex i : feedthrough.inputs()) {
    if (i < 0 || i >= num_input_ports())
      throw Error(std::string(caller) + ": " + what + " of system '" + name() + "' declares feedthrough from input index " +
                  std::to_string(int(i)) + ", but the system has " + std::to_string(num_input_ports()) +
                  " input ports (declare inputs before the outputs that read them)");
    AddUnique(&inputs, i);
  }
  return inputs;
}

void LeafSystem::ResolveCaches(const char* caller, const std::string& what, const std::vector<CacheIndex>& caches,
                               std::vector<InputPortIndex>* inputs, std::vector<CacheIndex>* closure) const {
  for (CacheIndex c : caches) {
    if (c < 0 || c >= static_cast<int>(caches_.size()))
      throw Error(std::string(caller) + ": " + what + " of system '" + name() + "' reads cache entry index " +
                  std::to_string(int(c)) + ", but the system has " + std::to_string(caches_.size()) +
                  " cache entries (declare a cache entry before what reads it)");
    closure->push_back(c);
    for (CacheIndex p : caches_[c].caches) closure->push_back(p);
    for (InputPortIndex i : caches_[c].inputs) AddUnique(inputs, i);
  }
  std::sort(closure->begin(), closure->end(), [](CacheIndex a, CacheIndex b) { return int(a) < int(b); });
  closure->erase(std::unique(closure->begin(), closure->end()), closure->end());
}

OutputPortIndex LeafSystem::DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                                    OutputCalc calc, std::vector<CacheIndex> caches) {
  name = OutputPortName(std::move(name));
  if (!calc) throw Error("DeclareVectorOutputPort: output port '" + name + "' of system '" + this->name() +
                         "' needs a calc function");
  const std::string what = "output port '" + name + "'";
  std::vector<InputPortIndex> inputs = ResolveFeedthrough("DeclareVectorOutputPort", what, feedthrough);
  std::vector<CacheIndex> closure;
  ResolveCaches("DeclareVectorOutputPort", what, caches, &inputs, &closure);
  const OutputPortIndex index = SystemAccess::AddOutputPort(*this, std::move(name), size, std::move(inputs), std::move(calc));
  PortAccess::set_caches(SystemAccess::mutable_output_port(*this, index), std::move(closure));
  return index;
}

void LeafSystem::SetMemberCalc(OutputPortIndex index, void (LeafSystem::*calc)(const Context&, VectorRef) const) {
  PortAccess::set_member_calc(SystemAccess::mutable_output_port(*this, index), calc);
}

OutputPortIndex LeafSystem::DeclareStateOutputPort(std::string name, int start, int size) {
  name = OutputPortName(std::move(name));
  if (start < 0 || size <= 0 || start + size > num_continuous_states())
    throw Error("DeclareStateOutputPort: output port '" + name + "' of system '" + this->name() +
                "' shows continuous state [" + std::to_string(start) + ", " + std::to_string(start + size) +
                "), but the system has " + std::to_string(num_continuous_states()) +
                " continuous states (declare the state first)");
  // The calc serves callers that want a copy (CalcOutput into their vector).
  const OutputPortIndex index = SystemAccess::AddOutputPort(
      *this, name, size, {},
      [start, size](const Context& c, VectorRef y) { y = c.continuous_state().segment(start, size); });
  PortAccess::set_state_view(SystemAccess::mutable_output_port(*this, index), start);
  return index;
}

OutputPortIndex LeafSystem::DeclareParameterOutputPort(std::string name, ParameterIndex parameter) {
  name = OutputPortName(std::move(name));
  if (parameter < 0 || parameter >= static_cast<int>(parameters_.size()))
    throw Error("DeclareParameterOutputPort: output port '" + name + "' of system '" + this->name() +
                "' shows parameter index " + std::to_string(int(parameter)) + ", but the system has " +
                std::to_string(parameters_.size()) + " numeric parameters (declare the parameter first)");
  const int size = static_cast<int>(parameters_[parameter].default_value.size());
  if (size == 0)
    throw Error("DeclareParameterOutputPort: output port '" + name + "' of system '" + this->name() +
                "' shows parameter '" + parameters_[parameter].name + "', which is empty");
  const OutputPortIndex index = SystemAccess::AddOutputPort(
      *this, std::move(name), size, {}, [parameter](const Context& c, VectorRef y) { y = c.numeric_parameter(parameter); });
  PortAccess::set_parameter_view(SystemAccess::mutable_output_port(*this, index), parameter);
  return index;
}

OutputPortIndex LeafSystem::AddCacheOutputPort(std::string name, CacheIndex cache, const void* type, int size,
                                               std::ptrdiff_t offset, OutputCalc copy) {
  name = OutputPortName(std::move(name));
  if (cache < 0 || cache >= static_cast<int>(caches_.size()))
    throw Error("DeclareCacheOutputPort: output port '" + name + "' of system '" + this->name() +
                "' shows cache entry index " + std::to_string(int(cache)) + ", but the system has " +
                std::to_string(caches_.size()) + " cache entries (declare the cache entry first)");
  if (caches_[cache].type != type)
    throw Error("DeclareCacheOutputPort: output port '" + name + "' of system '" + this->name() +
                "' names a member of a different type than cache entry '" + caches_[cache].name + "' holds");
  std::vector<InputPortIndex> inputs;
  std::vector<CacheIndex> closure;
  ResolveCaches("DeclareCacheOutputPort", "output port '" + name + "'", {cache}, &inputs, &closure);
  const OutputPortIndex index = SystemAccess::AddOutputPort(*this, std::move(name), size, std::move(inputs), std::move(copy));
  OutputPort& port = SystemAccess::mutable_output_port(*this, index);
  PortAccess::set_caches(port, std::move(closure));
  PortAccess::set_cache_view(port, cache, offset);
  return index;
}

CacheIndex LeafSystem::AddCacheEntry(std::string name, Feedthrough inputs, std::vector<CacheIndex> caches,
                                     std::any model, std::function<void(const Context&, void*)> calc,
                                     void* (*value_in)(std::any&), const void* type) {
  for (const CacheEntry& e : caches_)
    if (e.name == name)
      throw Error("DeclareCacheEntry: system '" + this->name() + "' already has a cache entry '" + name + "'");
  const std::string what = "cache entry '" + name + "'";
  CacheEntry entry;
  entry.inputs = ResolveFeedthrough("DeclareCacheEntry", what, inputs);
  ResolveCaches("DeclareCacheEntry", what, caches, &entry.inputs, &entry.caches);
  entry.name = std::move(name);
  entry.model = std::move(model);
  entry.calc = std::move(calc);
  entry.value_in = value_in;
  entry.type = type;
  caches_.push_back(std::move(entry));
  return CacheIndex(static_cast<int>(caches_.size()) - 1);
}

void LeafSystem::DeclareContinuousState(int size) {
  CheckVectorSize(size, "DeclareContinuousState: the continuous state of system '" + name() + "'");
  DeclareContinuousState(Vector::Zero(size));
}

void LeafSystem::DeclareContinuousState(const Vector& initial_value, std::vector<std::string> names) {
  if (num_continuous_states() > 0)
    throw Error("DeclareContinuousState: system '" + name() + "' declared its continuous state twice");
  CheckVectorSize(initial_value.size(), "DeclareContinuousState: the continuous state of system '" + name() + "'");
  if (!names.empty() && static_cast<int>(names.size()) != initial_value.size())
    throw Error("DeclareContinuousState: system '" + name() + "' gave " + std::to_string(names.size()) +
                " state names for " + std::to_string(initial_value.size()) + " states");
  default_xc_ = initial_value;
  xc_names_ = std::move(names);
  SystemAccess::set_num_continuous_states(*this, static_cast<int>(initial_value.size()));
}

void LeafSystem::DeclareDiscreteState(const Vector& initial_value) {
  if (num_discrete_states() > 0)
    throw Error("DeclareDiscreteState: system '" + name() + "' declared its discrete state twice");
  CheckVectorSize(initial_value.size(), "DeclareDiscreteState: the discrete state of system '" + name() + "'");
  default_xd_ = initial_value;
  SystemAccess::set_num_discrete_states(*this, static_cast<int>(initial_value.size()));
}

ParameterIndex LeafSystem::DeclareNumericParameter(std::string name, const Vector& default_value) {
  CheckName(name, "DeclareNumericParameter: system '" + this->name() + "': the parameter");
  if (default_value.size() > limits::kMaxVectorSize)
    CheckVectorSize(default_value.size(), "DeclareNumericParameter: parameter '" + name + "' of system '" +
                                               this->name() + "'");
  for (const auto& p : parameters_)
    if (p.name == name)
      throw Error("DeclareNumericParameter: system '" + this->name() + "' already has a parameter '" + name + "'");
  parameters_.push_back({std::move(name), default_value});
  return ParameterIndex(static_cast<int>(parameters_.size()) - 1);
}

const std::string& LeafSystem::numeric_parameter_name(ParameterIndex index) const {
  if (index < 0 || index >= num_numeric_parameters())
    throw Error("numeric_parameter_name: system '" + path_name() + "' has no parameter with index " +
                std::to_string(int(index)) + " (it has " + std::to_string(num_numeric_parameters()) + ")");
  return parameters_[index].name;
}

const Vector& LeafSystem::default_numeric_parameter(ParameterIndex index) const {
  if (index < 0 || index >= num_numeric_parameters())
    throw Error("default_numeric_parameter: system '" + path_name() + "' has no parameter with index " +
                std::to_string(int(index)) + " (it has " + std::to_string(num_numeric_parameters()) + ")");
  return parameters_[index].default_value;
}

ParameterIndex LeafSystem::GetParameterIndex(const std::string& name) const {
  std::vector<std::string> names;
  for (size_t i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].name == name) return ParameterIndex(static_cast<int>(i));
    names.push_back(parameters_[i].name);
  }
  throw Error("GetParameterIndex: system '" + this->name() + "' has no parameter '" + name +
              "'; valid parameters: " + QuoteList(names));
}

namespace {
void CheckTiming(const std::string& who, const char* what, double period, double offset) {
  if (!std::isfinite(period) || period <= 0.0)
    throw Error(std::string(what) + ": system '" + who + "' needs a finite period > 0, got " +
                std::to_string(period));
  if (!std::isfinite(offset) || offset < 0.0)
    throw Error(std::string(what) + ": system '" + who + "' needs a finite offset >= 0, got " +
                std::to_string(offset));
}
}  // namespace

std::string LeafSystem::UpdateWhat() const {
  return "DeclarePeriodicDiscreteUpdate: system '" + name() + "': the update";
}

std::string LeafSystem::PublishWhat() const { return "DeclarePeriodicPublish: system '" + name() + "': the publish"; }

std::string LeafSystem::WitnessWhat(const std::string& witness) const {
  return "DeclareWitnessFunction: witness '" + witness + "' of system '" + name() + "': the handler";
}

void LeafSystem::AddPeriodicDiscreteUpdate(double period, double offset, DiscreteUpdateFn update) {
  CheckTiming(name(), "DeclarePeriodicDiscreteUpdate", period, offset);
  if (num_discrete_states() == 0)
    throw Error("DeclarePeriodicDiscreteUpdate: system '" + name() +
                "' has no discrete state; call DeclareDiscreteState first");
  update_timings_.push_back({period, offset});
  updates_.push_back(std::move(update));
}

void LeafSystem::AddPublish(double period, double offset, bool per_step, ContextHandler publish) {
  if (!per_step) CheckTiming(name(), "DeclarePeriodicPublish", period, offset);
  publish_timings_.push_back({period, offset});
  publishes_.push_back(std::move(publish));
}

void LeafSystem::AddWitnessFunction(std::string name, CrossingDirection direction, WitnessGuard guard,
                                    ContextHandler handler, const Feedthrough* reads, std::vector<CacheIndex> caches) {
  const std::string what = "witness '" + name + "'";
  if (witnesses_.size() >= static_cast<std::size_t>(limits::kMaxWitnesses))
    throw Error("DeclareWitnessFunction: " + what + " would be witness function " +
                std::to_string(witnesses_.size() + 1) + " of system '" + this->name() + "', more than the limit of " +
                std::to_string(limits::kMaxWitnesses) + " (limits::kMaxWitnesses)");
  if (!guard) throw Error("DeclareWitnessFunction: " + what + " of system '" + this->name() + "' needs a guard function");
  WitnessDeclaration w;
  if (reads != nullptr) {
    w.inputs = ResolveFeedthrough("DeclareWitnessFunction", what, *reads);
    ResolveCaches("DeclareWitnessFunction", what, caches, &w.inputs, &w.caches);
    w.reads_declared = true;
  }
  w.name = std::move(name);
  w.direction = direction;
  witness_declarations_.push_back(std::move(w));
  witnesses_.push_back({std::move(guard), std::move(handler)});
}

void LeafSystem::DeclareSwitchWitness(std::string name, CrossingDirection direction, Feedthrough reads,
                                      WitnessGuard guard) {
  DeclareWitnessFunction(std::move(name), direction, std::move(reads), std::move(guard),
                         [](Context&) { return EventStatus::DidNothing(); });
}

void LeafSystem::DeclareInputLevelWitness(std::string name, InputPortIndex u, int entry, double level) {
  DeclareSwitchWitness(std::move(name), CrossingDirection::kBoth, Feedthrough::On({u}),
                       [u, entry, level](const Context& c) { return c.input(u)(entry) - level; });
}

void LeafSystem::AddInitializationEvent(ContextHandler handler) { init_events_.push_back(std::move(handler)); }

void LeafSystem::DeclareTimeBreakpoints(std::vector<double> times) {
  for (double t : times)
    if (!std::isfinite(t))
      throw Error("DeclareTimeBreakpoints: system '" + name() + "' declared a non-finite breakpoint");
  breakpoints_.insert(breakpoints_.end(), times.begin(), times.end());
}

std::string LeafSystem::continuous_state_name(int i) const {
  if (i >= 0 && i < static_cast<int>(xc_names_.size())) return xc_names_[i];
  return "x" + std::to_string(i);
}

void LeafSystem::DoCalcTimeDerivatives(const Context&, VectorRef) const {
  throw Error("CalcTimeDerivatives: system '" + name() +
              "' declares continuous state but does not override DoCalcTimeDerivatives");
}

void LeafSystem::CalcCaches(const Context& context, const std::vector<CacheIndex>& which) const {
  for (CacheIndex c : which) caches_[c].calc(context, internal::ContextAccess::cache_value(context, c));
}

void LeafSystem::CalcAllCaches(const Context& context) const {
  for (size_t c = 0; c < caches_.size(); ++c)
    caches_[c].calc(context, internal::ContextAccess::cache_value(context, static_cast<int>(c)));
}

void LeafSystem::DoCalcAllOutputs(const Context& context) const {
  CalcAllCaches(context);
  for (int j = 0; j < num_output_ports(); ++j) {
    const OutputPort& port = get_output_port(OutputPortIndex(j));
    if (!PortAccess::is_view(port))
      PortAccess::calc(port)(context, internal::ContextAccess::mutable_output_buffer(context, OutputPortIndex(j)));
  }
}

void LeafSystem::DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const {
  const OutputPort& port = get_output_port(index);
  CalcCaches(context, PortAccess::caches(port));
  PortAccess::calc(port)(context, out);
}

void LeafSystem::DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const {
  if (num_continuous_states() == 0) return;
  CalcAllCaches(context);  // on its own context nobody has evaluated them
  DoCalcTimeDerivatives(context, derivatives);
}

namespace {
// The most severe of `worst` and `status` (the earlier one on a tie).
void KeepMoreSevere(EventStatus* worst, EventStatus status) {
  if (status.severity() > worst->severity()) *worst = std::move(status);
}
}  // namespace

void LeafSystem::PrepareForEvent(const Context& context) const {
  if (context.is_root()) {  // the inputs are fixed values: only the caches to compute
    CalcAllCaches(context);
    return;
  }
  // A subsystem context inside a diagram: everything upstream (the block's
  // inputs and its caches) is computed with the diagram's outputs.
  const Context& root = internal::ContextAccess::root(context);
  SystemAccess::CalcAllOutputs(root.system(), root);
}

EventStatus LeafSystem::CalcDiscreteUpdate(const Context& context, VectorRef next) const {
  ValidateContext(context, "CalcDiscreteUpdate");
  if (next.size() != num_discrete_states())
    throw Error("CalcDiscreteUpdate: system '" + path_name() + "' has " + std::to_string(num_discrete_states()) +
                " discrete states, but the vector for the next state has size " + std::to_string(next.size()));
  PrepareForEvent(context);
  next = context.discrete_state();
  EventStatus worst = EventStatus::DidNothing();
  for (const auto& u : updates_) {
    KeepMoreSevere(&worst, u(context, next));
    if (worst.failed()) break;
  }
  return worst;
}

namespace {
void CheckWitnessIndex(const LeafSystem& leaf, int witness, const char* caller) {
  const int n = static_cast<int>(leaf.witness_functions().size());
  if (witness < 0 || witness >= n)
    throw Error(std::string(caller) + ": system '" + leaf.path_name() + "' has no witness function with index " +
                std::to_string(witness) + " (it has " + std::to_string(n) + ")");
}
}  // namespace

double LeafSystem::CalcWitnessValue(const Context& context, int witness) const {
  ValidateContext(context, "CalcWitnessValue");
  CheckWitnessIndex(*this, witness, "CalcWitnessValue");
  PrepareForEvent(context);
  return witnesses_[witness].guard(context);
}

EventStatus LeafSystem::HandleWitness(Context& context, int witness) const {
  ValidateContext(context, "HandleWitness");
  CheckWitnessIndex(*this, witness, "HandleWitness");
  PrepareForEvent(context);
  return witnesses_[witness].handler(context);
}

namespace {
EventStatus RunAll(const std::vector<ContextHandler>& handlers, Context& context) {
  EventStatus worst = EventStatus::DidNothing();
  for (const auto& h : handlers) {
    KeepMoreSevere(&worst, h(context));
    if (worst.failed()) break;
  }
  return worst;
}
}  // namespace

EventStatus LeafSystem::Publish(Context& context) const {
  ValidateContext(context, "Publish");
  PrepareForEvent(context);
  return RunAll(publishes_, context);
}

EventStatus LeafSystem::RunInitializationEvents(Context& context) const {
  ValidateContext(context, "RunInitializationEvents");
  PrepareForEvent(context);
  return RunAll(init_events_, context);
}

}  // namespace blockwork
