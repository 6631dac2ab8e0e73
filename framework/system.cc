#include <blockwork/framework/system.h>

#include <blockwork/framework/context.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/limits.h>

#include <algorithm>
#include <sstream>

namespace blockwork {

std::string QuoteList(const std::vector<std::string>& names, std::size_t max_items) {
  std::ostringstream os;
  const std::size_t shown = std::min(names.size(), max_items);
  for (size_t i = 0; i < shown; ++i) os << (i ? ", '" : "'") << names[i] << "'";
  if (shown < names.size()) os << " ... and " << names.size() - shown << " more";
  if (names.empty()) os << "(none)";
  return os.str();
}

std::string InputPort::qualified_name() const { return system_->name() + "." + name_; }
std::string OutputPort::qualified_name() const { return system_->name() + "." + name_; }

namespace {
// The root context of `context` with every output computed: what Eval and
// Calc on a subsystem context need before they read a leaf's buffers.
void CalcUpstream(const Context& context) {
  const Context& root = internal::ContextAccess::root(context);
  internal::SystemAccess::CalcAllOutputs(root.system(), root);
}
}  // namespace

ConstVectorMap InputPort::Eval(const Context& context) const {
  internal::SystemAccess::ValidateContext(*system_, context, "InputPort::Eval");
  if (!context.is_root()) CalcUpstream(context);
  return context.input(index_);
}

bool OutputPort::HasDirectFeedthrough(InputPortIndex input) const {
  for (InputPortIndex i : feedthrough_)
    if (i == input) return true;
  return false;
}

ConstVectorMap OutputPort::Eval(const Context& context) const {
  internal::SystemAccess::ValidateContext(*system_, context, "OutputPort::Eval");
  const VectorMap buffer = internal::ContextAccess::mutable_output_buffer(context, index_);
  if (!context.is_root()) CalcUpstream(context);
  else if (system_->is_diagram()) internal::SystemAccess::CalcAllOutputs(*system_, context);
  else internal::SystemAccess::DoCalcOutput(*system_, context, index_, buffer);  // a view assigns itself
  return ConstVectorMap(buffer.data(), buffer.size());
}

namespace {
// `existing` ports of one kind ("input ports") already declared: one more must stay within limits::kMaxPorts.
void CheckPortCount(int existing, const char* caller, const std::string& system, const char* kind) {
  if (existing >= limits::kMaxPorts)
    throw Error(std::string(caller) + ": system '" + system + "' would have more than " +
                std::to_string(limits::kMaxPorts) + " " + kind + " (limits::kMaxPorts)");
}
}  // namespace

System::System(std::string name) : name_(std::move(name)) { CheckName(name_, "System: the system"); }

System::~System() = default;

std::string System::path_name() const {
  return parent_ ? parent_->path_name() + "/" + name_ : name_;
}

const InputPort& System::get_input_port(InputPortIndex index) const {
  if (index < 0 || index >= num_input_ports())
    throw Error("get_input_port: system '" + name_ + "' has no input port with index " +
                std::to_string(int(index)) + " (it has " + std::to_string(num_input_ports()) + ")");
  return *inputs_[index];
}

const OutputPort& System::get_output_port(OutputPortIndex index) const {
  if (index < 0 || index >= num_output_ports())
    throw Error("get_output_port: system '" + name_ + "' has no output port with index " +
                std::to_string(int(index)) + " (it has " + std::to_string(num_output_ports()) + ")");
  return *outputs_[index];
}

namespace {
template <class Ports>
std::vector<std::string> PortNames(const Ports& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p->name());
  return names;
}
}  // namespace

const InputPort& System::get_input_port(const std::string& name) const {
  for (const auto& p : inputs_)
    if (p->name() == name) return *p;
  throw Error("get_input_port: system '" + name_ + "' has no input port '" + name +
              "'; valid input ports: " + QuoteList(PortNames(inputs_)));
}

const OutputPort& System::get_output_port(const std::string& name) const {
  for (const auto& p : outputs_)
    if (p->name() == name) return *p;
  throw Error("get_output_port: system '" + name_ + "' has no output port '" + name +
              "'; valid output ports: " + QuoteList(PortNames(outputs_)));
}

bool System::HasInputPort(const std::string& name) const {
  for (const auto& p : inputs_)
    if (p->name() == name) return true;
  return false;
}

bool System::HasOutputPort(const std::string& name) const {
  for (const auto& p : outputs_)
    if (p->name() == name) return true;
  return false;
}

const InputPort& System::get_input_port() const {
  if (num_input_ports() != 1)
    throw Error("get_input_port: system '" + name_ + "' has " + std::to_string(num_input_ports()) +
                " input ports, not exactly one; name the port: " + QuoteList(PortNames(inputs_)));
  return *inputs_[0];
}

const OutputPort& System::get_output_port() const {
  if (num_output_ports() != 1)
    throw Error("get_output_port: system '" + name_ + "' has " + std::to_string(num_output_ports()) +
                " output ports, not exactly one; name the port: " + QuoteList(PortNames(outputs_)));
  return *outputs_[0];
}

InputPortIndex System::AddInputPort(std::string name, int size) {
  CheckName(name, "DeclareInputPort: system '" + name_ + "': the input port");
  CheckVectorSize(size, "DeclareInputPort: input port '" + name + "' of system '" + name_ + "'");
  CheckPortCount(num_input_ports(), "DeclareInputPort", name_, "input ports");
  if (HasInputPort(name))
    throw Error("DeclareInputPort: system '" + name_ + "' already has an input port named '" + name + "'");
  InputPortIndex index(num_input_ports());
  inputs_.push_back(internal::PortAccess::NewInputPort(this, index, std::move(name), size));
  return index;
}

OutputPortIndex System::AddOutputPort(std::string name, int size, std::vector<InputPortIndex> feedthrough,
                                      OutputCalc calc) {
  CheckName(name, "DeclareVectorOutputPort: system '" + name_ + "': the output port");
  CheckVectorSize(size, "DeclareVectorOutputPort: output port '" + name + "' of system '" + name_ + "'");
  CheckPortCount(num_output_ports(), "DeclareVectorOutputPort", name_, "output ports");
  if (HasOutputPort(name))
    throw Error("DeclareVectorOutputPort: system '" + name_ + "' already has an output port named '" + name +
                "'");
  OutputPortIndex index(num_output_ports());
  outputs_.push_back(
      internal::PortAccess::NewOutputPort(this, index, std::move(name), size, std::move(feedthrough), std::move(calc)));
  return index;
}

void System::ValidateContext(const Context& context, const char* caller) const {
  if (&context.system() == this) return;
  const std::string theirs = context.system().path_name(), ours = path_name();
  std::string msg = theirs == ours ? std::string(caller) + ": the context was created by another system with the same "
                                                          "path '" + ours + "' (two different systems of that name)"
                                   : std::string(caller) + ": the context was created by system '" + theirs +
                                         "', not by system '" + ours + "'";
  if (context.is_root() && context.system().is_diagram() && !is_diagram())
    msg += "; for a block inside a diagram pass diagram_context.GetSubsystemContext(block)";
  else if (!context.is_root())
    msg += "; it is the context of a block inside a diagram";
  throw Error(msg);
}

void System::CalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const {
  ValidateContext(context, "CalcOutput");
  const OutputPort& port = get_output_port(index);
  if (out.size() != port.size())
    throw Error("CalcOutput: output port '" + port.name() + "' of system '" + name_ + "' has size " +
                std::to_string(port.size()) + ", but the output vector has size " + std::to_string(out.size()));
  if (context.is_root()) {
    DoCalcOutput(context, index, out);
  } else {
    CalcUpstream(context);
    out = internal::ContextAccess::output_buffer(context, index);
  }
}

void System::CalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  ValidateContext(context, "CalcTimeDerivatives");
  if (derivatives.size() != num_continuous_states())
    throw Error("CalcTimeDerivatives: system '" + name_ + "' has " + std::to_string(num_continuous_states()) +
                " continuous states, but the derivative vector has size " + std::to_string(derivatives.size()));
  if (context.is_root()) {
    DoCalcAllTimeDerivatives(context, derivatives);
  } else if (num_continuous_states() > 0) {  // a leaf inside a diagram: its inputs and caches first
    CalcUpstream(context);
    internal::LeafSystemAccess::DoCalcTimeDerivatives(static_cast<const LeafSystem&>(*this), context, derivatives);
  }
}

}  // namespace blockwork
