#include <blockwork/blocks/signal_logger.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/atomic_file.h>

#include <charconv>
#include <cmath>
#include <memory>

namespace blockwork {

// ---- SignalLog -----------------------------------------------------------

void SignalLog::Append(double t, const Eigen::Ref<const Vector>& value) {
  if (value.size() != size_) {
    throw Error("SignalLog::Append: value of size " + std::to_string(value.size()) +
                " in a log of size " + std::to_string(size_));
  }
  times_.push_back(t);
  data_.insert(data_.end(), value.data(), value.data() + size_);
}

void SignalLog::Clear() {
  times_.clear();
  data_.clear();
}

void SignalLog::Reserve(int num_samples) {
  times_.reserve(static_cast<size_t>(num_samples));
  data_.reserve(static_cast<size_t>(num_samples) * static_cast<size_t>(size_));
}

void SignalLog::WriteCsv(const std::string& path, const std::vector<std::string>& column_names) const {
  std::vector<std::string> header;
  if (column_names.empty()) {
    header.push_back("time");
    for (int i = 0; i < size_; ++i) header.push_back("u" + std::to_string(i));
  } else if (static_cast<int>(column_names.size()) == size_) {
    header.push_back("time");
    header.insert(header.end(), column_names.begin(), column_names.end());
  } else if (static_cast<int>(column_names.size()) == size_ + 1) {
    header = column_names;
  } else {
    throw Error("SignalLog::WriteCsv('" + path + "'): " + std::to_string(column_names.size()) +
                " column names for a log of size " + std::to_string(size_) + "; expected " +
                std::to_string(size_) + " (value columns) or " + std::to_string(size_ + 1) +
                " (with the time column)");
  }
  if (path.empty()) throw Error("SignalLog::WriteCsv: empty path");

  // Numbers as printf's %.17g (round trip) by std::to_chars: the text an
  // ostream writes at max_digits10, without the ostream's cost
  // (docs/performance.md, "CSV output").
  std::string text;
  char buf[32];
  auto append = [&](double x) {
    text.append(buf, std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17).ptr);
  };
  for (size_t j = 0; j < header.size(); ++j) text += (j ? "," : "") + header[j];
  text += '\n';
  for (int k = 0; k < num_samples(); ++k) {
    append(times_[static_cast<size_t>(k)]);
    const double* v = data_.data() + static_cast<size_t>(k) * static_cast<size_t>(size_);
    for (int i = 0; i < size_; ++i) {
      text += ',';
      append(v[i]);
    }
    text += '\n';
  }
  WriteFileAtomically(path, text, "SignalLog::WriteCsv");  // readers never see a half file
}

// ---- SignalLogger ----------------------------------------------------------

SignalLogger::SignalLogger(int size, std::string name)
    : LeafSystem(std::move(name)), size_(size), period_(0.0), offset_(0.0) {
  Init();
}

SignalLogger::SignalLogger(int size, double period, double offset, std::string name)
    : LeafSystem(std::move(name)), size_(size), period_(period), offset_(offset) {
  block_checks::CheckPositive("SignalLogger", this->name(), "period", period_);
  block_checks::CheckNonNegative("SignalLogger", this->name(), "offset", offset_);
  Init();
}

void SignalLogger::Init() {
  block_checks::CheckSize("SignalLogger", name(), "size", size_);
  u_ = DeclareInputPort("u", size_);
  log_ = DeclareAbstractState(SignalLog(size_));
  const InputPortIndex u = u_;
  const AbstractStateIndex log = log_;
  auto record = [u, log](Context& c) {
    c.get_mutable_abstract_state<SignalLog>(log).Append(c.time(), c.input(u));
  };
  if (per_step()) {
    DeclarePerStepPublish(std::move(record));
  } else {
    DeclarePeriodicPublish(period_, offset_, std::move(record));
  }
}

const SignalLog& SignalLogger::GetLog(const Context& context) const {
  return block_checks::OwnContext(*this, context).get_abstract_state<SignalLog>(log_);
}

SignalLog& SignalLogger::GetMutableLog(Context& context) const {
  return block_checks::OwnContext(*this, context).get_mutable_abstract_state<SignalLog>(log_);
}

SignalLogger* LogVectorOutput(const OutputPort& port, DiagramBuilder& builder, double period) {
  const System& source = port.system();
  if (!builder.HasSystem(source.name()) || &builder.GetSystemByName(source.name()) != &source)
    throw Error("LogVectorOutput: output port '" + port.name() + "' of system '" + source.path_name() +
                "' is not in builder '" + builder.name() + "'; add its system to the builder first");
  const std::string base = source.name() + "_" + port.name() + "_log";
  std::string name = base;
  for (int k = 2; builder.HasSystem(name); ++k) name = base + std::to_string(k);
  if (!(period >= 0.0) || !std::isfinite(period))
    block_checks::Throw("LogVectorOutput", name, "period", block_checks::FormatDouble(period),
                        "0 (every step) or a finite period > 0");
  std::unique_ptr<SignalLogger> logger = period == 0.0 ? std::make_unique<SignalLogger>(port.size(), name)
                                                       : std::make_unique<SignalLogger>(port.size(), period, 0.0, name);
  SignalLogger* added = builder.AddSystem(std::move(logger));
  builder.Connect(port, added->get_input_port(added->u()));
  return added;
}

}  // namespace blockwork
