#include <blockwork/blocks/block_registry.h>

#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/demux.h>
#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/gaussian_noise_source.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/mux.h>
#include <blockwork/blocks/product.h>
#include <blockwork/blocks/range_stop.h>
#include <blockwork/blocks/saturation.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/limits.h>

#include <cxxabi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <typeinfo>
#include <numeric>
#include <utility>

namespace blockwork {

using block_checks::FormatDouble;
using Kind = BlockParameterSpec::Kind;

// ---- BlockArguments ----------------------------------------------------------

void BlockArguments::Fail(const std::string& key, const std::string& what) const {
  throw Error("MakeBlock('" + type_ + "', '" + name_ + "'): parameter '" + key + "' " + what);
}

const std::vector<double>& BlockArguments::numbers(const std::string& key) const {
  auto it = numbers_.find(key);
  if (it == numbers_.end()) Fail(key, "is missing");
  return it->second;
}

Vector BlockArguments::vector(const std::string& key) const {
  const std::vector<double>& v = numbers(key);
  if (v.empty()) Fail(key, "is empty; expected at least one number");
  return Eigen::Map<const Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Vector BlockArguments::vector(const std::string& key, int size) const {
  Vector v = vector(key);
  if (size <= 0 || size > limits::kMaxVectorSize)  // before a vector of `size` entries is made
    Fail(key, "would need " + std::to_string(size) + " entries; expected 1.." + std::to_string(limits::kMaxVectorSize) +
                  " (limits::kMaxVectorSize)");
  if (v.size() == 1 && size != 1) return Vector::Constant(size, v[0]);
  if (v.size() != size) {
    Fail(key, "has " + std::to_string(v.size()) + " numbers; expected 1 or " + std::to_string(size));
  }
  return v;
}

Vector BlockArguments::vector_or(const std::string& key, int size, double default_value) const {
  if (has(key)) return vector(key, size);
  if (size <= 0 || size > limits::kMaxVectorSize)
    Fail(key, "would need " + std::to_string(size) + " entries; expected 1.." + std::to_string(limits::kMaxVectorSize) +
                  " (limits::kMaxVectorSize)");
  return Vector::Constant(size, default_value);
}

int BlockArguments::vector_size(std::initializer_list<const char*> keys) const {
  if (numbers_.count("size")) {
    const int size = integer("size");
    if (size <= 0 || size > limits::kMaxVectorSize)  // before a vector of `size` entries is made
      Fail("size", "is " + std::to_string(size) + "; expected 1.." + std::to_string(limits::kMaxVectorSize) +
                       " (limits::kMaxVectorSize)");
    return size;
  }
  std::size_t size = 1;
  for (const char* key : keys)
    if (auto it = numbers_.find(key); it != numbers_.end()) size = std::max(size, it->second.size());
  return static_cast<int>(size);
}

double BlockArguments::scalar(const std::string& key) const {
  const std::vector<double>& v = numbers(key);
  if (v.size() != 1) Fail(key, "has " + std::to_string(v.size()) + " numbers; expected exactly one");
  return v[0];
}

double BlockArguments::scalar(const std::string& key, double default_value) const {
  return numbers_.count(key) ? scalar(key) : default_value;
}

namespace {
bool IsIntegral(double x, double limit) { return std::isfinite(x) && x == std::floor(x) && std::abs(x) <= limit; }
}  // namespace

int BlockArguments::integer(const std::string& key) const {
  const double x = scalar(key);
  if (!IsIntegral(x, 2147483647.0)) Fail(key, "is " + FormatDouble(x) + "; expected an integer");
  return static_cast<int>(x);
}

int BlockArguments::integer(const std::string& key, int default_value) const {
  return numbers_.count(key) ? integer(key) : default_value;
}

std::vector<int> BlockArguments::integers(const std::string& key) const {
  std::vector<int> out;
  for (double x : numbers(key)) {
    if (!IsIntegral(x, 2147483647.0)) {
      Fail(key, "contains " + FormatDouble(x) + "; expected integers");
    }
    out.push_back(static_cast<int>(x));
  }
  return out;
}

std::uint64_t BlockArguments::unsigned_integer(const std::string& key, std::uint64_t default_value) const {
  if (!numbers_.count(key)) return default_value;
  const double x = scalar(key);
  // Doubles represent every integer up to 2^53 exactly.
  if (!IsIntegral(x, 9007199254740992.0) || x < 0.0) {
    Fail(key, "is " + FormatDouble(x) + "; expected an integer in [0, 2^53]");
  }
  return static_cast<std::uint64_t>(x);
}

bool BlockArguments::flag(const std::string& key, bool default_value) const {
  if (!numbers_.count(key)) return default_value;
  const double x = scalar(key);
  if (x != 0.0 && x != 1.0) Fail(key, "is " + FormatDouble(x) + "; expected 0 or 1");
  return x == 1.0;
}

Matrix BlockArguments::matrix(const std::string& key) const {
  const std::vector<double>& v = numbers(key);
  const double cap = limits::kMaxVectorSize;
  auto dimension = [&](std::size_t i, const char* what) {
    if (v.size() <= i || !IsIntegral(v[i], cap) || v[i] < 1.0)
      Fail(key, std::string("needs ") + what + " (an integer in 1.." + std::to_string(limits::kMaxVectorSize) +
                    ") as its " + (i == 0 ? "first" : "second") +
                    " number; a matrix is {rows, cols, then rows*cols entries row by row}");
    return static_cast<int>(v[i]);
  };
  const int rows = dimension(0, "rows"), cols = dimension(1, "cols");
  const std::size_t entries = v.size() - 2;
  const std::size_t expected = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (entries != expected)
    Fail(key, "is " + std::to_string(rows) + "x" + std::to_string(cols) + " with " + std::to_string(entries) +
                  " entries; expected rows*cols = " + std::to_string(expected));
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data() + 2, rows,
                                                                                                   cols);
}

std::vector<double> MatrixParameter(const Matrix& m) {
  std::vector<double> v = {static_cast<double>(m.rows()), static_cast<double>(m.cols())};
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  return v;
}

std::vector<double> VectorParameter(const Eigen::Ref<const Vector>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

const std::string& BlockArguments::string(const std::string& key) const {
  auto it = strings_.find(key);
  if (it == strings_.end()) Fail(key, "is missing");
  return it->second;
}

// ---- BlockRegistry -----------------------------------------------------------

void BlockRegistry::Register(const std::string& type, BlockType spec) {
  if (type.empty()) throw Error("BlockRegistry::Register: empty type name");
  if (!spec.factory) throw Error("BlockRegistry::Register('" + type + "'): no factory");
  if (Has(type)) throw Error("BlockRegistry::Register: type '" + type + "' is already registered");
  if ((spec.block_class == nullptr) != !spec.save) {
    throw Error("BlockRegistry::Register('" + type + "'): block_class and save must be set together");
  }
  if (spec.block_class != nullptr) saver_of_class_.emplace(std::type_index(*spec.block_class), type);
  types_.emplace(type, std::move(spec));
}

std::vector<std::string> BlockRegistry::type_names() const {
  std::vector<std::string> names;
  for (const auto& entry : types_) names.push_back(entry.first);
  return names;
}

const BlockType& BlockRegistry::Get(const std::string& type) const {
  auto it = types_.find(type);
  if (it == types_.end()) {
    throw Error("MakeBlock: unknown block type '" + type + "'; valid types: " + QuoteList(type_names()));
  }
  return it->second;
}

namespace {

const char* KindName(Kind kind) {
  switch (kind) {
    case Kind::kString: return "string";
    case Kind::kMatrix: return "matrix";
    case Kind::kNumbers: break;
  }
  return "numbers";
}

// "k = 1, signs = \"+-\"" in the order the type declares its parameters.
std::string ExampleText(const BlockType& spec) {
  std::string text;
  for (const BlockParameterSpec& p : spec.parameters) {
    std::string value;
    if (auto it = spec.example_numbers.find(p.key); it != spec.example_numbers.end()) {
      const std::vector<double>& v = it->second;
      value = v.size() == 1 ? FormatDouble(v[0])
                            : block_checks::FormatVector(Eigen::Map<const Vector>(v.data(), Eigen::Index(v.size())));
    } else if (auto st = spec.example_strings.find(p.key); st != spec.example_strings.end()) {
      value = "\"" + st->second + "\"";
    } else {
      continue;
    }
    text += (text.empty() ? "" : ", ") + p.key + " = " + value;
  }
  return text.empty() ? "the defaults" : text;
}

std::string PortLines(const System& block) {
  std::string out;
  for (int i = 0; i < block.num_input_ports(); ++i) {
    const InputPort& u = block.get_input_port(InputPortIndex(i));
    out += "    input " + u.name() + " (size " + std::to_string(u.size()) + ")\n";
  }
  for (int i = 0; i < block.num_output_ports(); ++i) {
    const OutputPort& y = block.get_output_port(OutputPortIndex(i));
    std::string reads;
    for (InputPortIndex u : y.feedthrough()) {
      reads += (reads.empty() ? "" : ", ") + block.get_input_port(u).name();
    }
    out += "    output " + y.name() + " (size " + std::to_string(y.size()) + ") reads " +
           (reads.empty() ? "no input" : reads) + "\n";
  }
  if (block.num_input_ports() == 0 && block.num_output_ports() == 0) out += "    none\n";
  return out;
}

}  // namespace

std::string BlockRegistry::Describe(const std::string& type) const {
  const BlockType& spec = Get(type);
  std::string out = type + ": " + spec.description + "\n";
  for (const BlockParameterSpec& p : spec.parameters) {
    out += "  " + p.key + " (" + KindName(p.kind) + ", " +
           (p.required ? "required" : "optional") + "): " + p.description + "\n";
  }
  // Port counts and sizes depend on the parameters: build the example.
  const std::string example = ExampleText(spec);
  std::unique_ptr<System> block;
  try {
    block = Make(type, "example", spec.example_numbers, spec.example_strings);
  } catch (const std::exception& e) {
    return out + "  ports: not listed (building with " + example + " failed: " + e.what() + ")\n";
  }
  if (block == nullptr) return out + "  ports: not listed (the factory returned no block)\n";
  return out + "  ports, as built with " + example + ":\n" + PortLines(*block);
}

std::unique_ptr<System> BlockRegistry::Make(const std::string& type, const std::string& name,
                                            const ParameterMap& numbers,
                                            const StringParameterMap& strings) const {
  const BlockType& spec = Get(type);
  const std::string where = "MakeBlock('" + type + "', '" + name + "'): ";
  std::vector<std::string> valid;
  for (const BlockParameterSpec& p : spec.parameters) valid.push_back(p.key);
  auto find = [&spec](const std::string& key) -> const BlockParameterSpec* {
    for (const BlockParameterSpec& p : spec.parameters) {
      if (p.key == key) return &p;
    }
    return nullptr;
  };
  auto check_given = [&](const std::string& key, Kind kind) {
    const BlockParameterSpec* p = find(key);
    if (p == nullptr) {
      throw Error(where + "unknown parameter '" + key + "'; valid parameters: " + QuoteList(valid));
    }
    if ((p->kind == Kind::kString) != (kind == Kind::kString)) {
      throw Error(where + "parameter '" + key + "' must be " +
                  (p->kind == Kind::kString ? "a string" : "a list of numbers"));
    }
  };
  for (const auto& entry : numbers) check_given(entry.first, Kind::kNumbers);
  for (const auto& entry : strings) check_given(entry.first, Kind::kString);
  for (const BlockParameterSpec& p : spec.parameters) {
    const bool given = p.kind == Kind::kString ? strings.count(p.key) != 0 : numbers.count(p.key) != 0;
    if (p.required && !given) {
      throw Error(where + "missing parameter '" + p.key + "' (" + p.description + ")");
    }
  }
  const BlockArguments args(type, name, numbers, strings);
  return spec.factory(args);
}

namespace {
std::string ClassName(const System& block) {
  int status = 0;
  char* name = abi::__cxa_demangle(typeid(block).name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name != nullptr ? name : typeid(block).name();
  std::free(name);
  return out;
}
}  // namespace

bool BlockRegistry::CanSave(const System& block) const {
  return saver_of_class_.count(std::type_index(typeid(block))) != 0;
}

BlockRecipe BlockRegistry::Save(const System& block) const {
  auto it = saver_of_class_.find(std::type_index(typeid(block)));
  if (it == saver_of_class_.end()) {
    throw Error(std::string(block.is_diagram() ? "diagram" : "block") + " '" + block.path_name() +
                "' (class " + ClassName(block) +
                ") cannot be saved: no registered block type saves this class");
  }
  BlockRecipe recipe;
  recipe.type = it->second;
  types_.at(it->second).save(block, recipe);
  if (!Has(recipe.type)) {
    throw Error("BlockRegistry::Save('" + block.path_name() + "'): the saver of type '" + it->second +
                "' names the unregistered type '" + recipe.type + "'");
  }
  return recipe;
}

// ---- BlockParameterSpec -------------------------------------------------------

BlockParameterSpec BlockParameterSpec::Required(std::string key, std::string description) {
  return {std::move(key), Kind::kNumbers, true, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::Optional(std::string key, std::string description) {
  return {std::move(key), Kind::kNumbers, false, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::RequiredMatrix(std::string key, std::string description) {
  return {std::move(key), Kind::kMatrix, true, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::OptionalMatrix(std::string key, std::string description) {
  return {std::move(key), Kind::kMatrix, false, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::RequiredString(std::string key, std::string description) {
  return {std::move(key), Kind::kString, true, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::OptionalString(std::string key, std::string description) {
  return {std::move(key), Kind::kString, false, std::move(description)};
}
BlockParameterSpec BlockParameterSpec::ZeroCrossings(const std::string& where) {
  return Optional("zero_crossings", "1 (default): witnesses " + where + "; 0: none");
}

// ---- the primitive blocks ------------------------------------------------------

namespace {

using Spec = BlockParameterSpec;
constexpr auto Req = &Spec::Required;
constexpr auto Opt = &Spec::Optional;
constexpr auto OptMatrix = &Spec::OptionalMatrix;
constexpr auto OptString = &Spec::OptionalString;

std::unique_ptr<System> MakeGain(const BlockArguments& a) {
  if (a.has("k") && a.has("matrix")) a.Fail("matrix", "cannot be given together with 'k'");
  if (!a.has("k") && !a.has("matrix")) a.Fail("k", "is missing (give 'k' with 'size', or 'matrix')");
  if (a.has("k")) return std::make_unique<Gain>(a.scalar("k"), a.integer("size", 1), a.name());
  if (a.has("size")) a.Fail("size", "goes with 'k', not 'matrix' (its shape is the matrix's)");
  return std::make_unique<Gain>(a.matrix("matrix"), a.name());
}

std::unique_ptr<System> MakeAdder(const BlockArguments& a) {
  const int size = a.integer("size");
  if (a.has("signs") && a.has("num_inputs")) a.Fail("num_inputs", "cannot be given together with 'signs'");
  if (!a.has("signs") && !a.has("num_inputs")) {
    a.Fail("signs", "is missing (give 'signs', e.g. \"+-\", or 'num_inputs')");
  }
  if (a.has("signs")) return std::make_unique<Adder>(a.string("signs"), size, a.name());
  return std::make_unique<Adder>(a.integer("num_inputs"), size, a.name());
}

std::unique_ptr<System> MakeIntegrator(const BlockArguments& a) {
  if (a.has("initial_value")) {
    return std::make_unique<Integrator>(a.vector("initial_value", a.vector_size({"initial_value"})), a.name());
  }
  if (!a.has("size")) a.Fail("size", "is missing (give 'size' or 'initial_value')");
  return std::make_unique<Integrator>(a.integer("size"), a.name());
}

std::unique_ptr<System> MakeDemux(const BlockArguments& a) {
  const std::vector<int> sizes = a.integers("output_sizes");
  const int sum = std::accumulate(sizes.begin(), sizes.end(), 0);
  return std::make_unique<Demux>(a.integer("input_size", sum), sizes, a.name());
}

// The `lower` and `upper` limits of a range block (Saturation, RangeStop),
// each of `size` entries or repeated from one number.
std::pair<Vector, Vector> Limits(const BlockArguments& a) {
  const int size = a.vector_size({"lower", "upper"});
  return {a.vector("lower", size), a.vector("upper", size)};
}

std::unique_ptr<System> MakeZoh(const BlockArguments& a) {
  const double period = a.scalar("period");
  const double offset = a.scalar("offset", 0.0);
  if (a.has("initial_value")) {
    return std::make_unique<ZeroOrderHold>(a.vector("initial_value", a.vector_size({"initial_value"})), period,
                                           offset, a.name());
  }
  if (!a.has("size")) a.Fail("size", "is missing (give 'size' or 'initial_value')");
  return std::make_unique<ZeroOrderHold>(a.integer("size"), period, offset, a.name());
}

std::unique_ptr<System> MakeNoise(const BlockArguments& a) {
  return std::make_unique<GaussianNoiseSource>(a.vector("std", a.vector_size({"std"})), a.scalar("period"),
                                               a.unsigned_integer("seed", 0), a.name(),
                                               a.scalar("offset", 0.0));
}

std::unique_ptr<System> MakeLag(const BlockArguments& a) {
  const int size = a.vector_size({"tau"});
  FirstOrderLag::Options options;
  if (a.has("initial_value")) options.initial_value = a.vector("initial_value", size);
  options.start_at_rest = a.flag("start_at_rest", false);
  return std::make_unique<FirstOrderLag>(a.vector("tau", size), a.name(), options);
}

std::unique_ptr<System> MakeLogger(const BlockArguments& a) {
  const int size = a.integer("size");
  if (!a.has("period")) {
    if (a.has("offset")) a.Fail("offset", "needs 'period' (without it the logger records every step)");
    return std::make_unique<SignalLogger>(size, a.name());
  }
  return std::make_unique<SignalLogger>(size, a.scalar("period"), a.scalar("offset", 0.0), a.name());
}

// ---- their savers: every parameter the factory reads back, explicitly

// A parameter that is a list of integers (sizes).
std::vector<double> Integers(const std::vector<int>& v) { return std::vector<double>(v.begin(), v.end()); }

void SaveConstant(const Constant& b, BlockRecipe& r) { r.numbers["value"] = VectorParameter(b.value()); }

void SaveGain(const Gain& g, BlockRecipe& r) {
  if (g.is_scalar()) {
    r.numbers["k"] = {g.default_gain()(0, 0)};
    r.numbers["size"] = {double(g.input_size())};
  } else {
    r.numbers["matrix"] = MatrixParameter(g.default_gain());
  }
}

void SaveAdder(const Adder& b, BlockRecipe& r) {
  // "signs" says all that "num_inputs" would (and excludes it).
  r.numbers["size"] = {double(b.size())};
  r.strings["signs"] = b.signs();
}

void SaveIntegrator(const Integrator& b, BlockRecipe& r) {
  r.numbers["size"] = {double(b.size())};
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
}

void SaveMux(const Mux& b, BlockRecipe& r) { r.numbers["input_sizes"] = Integers(b.input_sizes()); }

void SaveDemux(const Demux& b, BlockRecipe& r) {
  r.numbers["output_sizes"] = Integers(b.output_sizes());
  r.numbers["input_size"] = {double(b.input_size())};
}

// "lower", "upper" and "size" of a range block (Saturation, RangeStop).
template <class Block>
void SaveLimits(const Block& b, BlockRecipe& r) {
  r.numbers["lower"] = VectorParameter(b.lower());
  r.numbers["upper"] = VectorParameter(b.upper());
  r.numbers["size"] = {double(b.lower().size())};
}

void SaveSaturation(const Saturation& b, BlockRecipe& r) {
  SaveLimits(b, r);
  r.numbers["zero_crossings"] = {b.zero_crossings() ? 1.0 : 0.0};
}

void SaveZoh(const ZeroOrderHold& b, BlockRecipe& r) {
  r.numbers["period"] = {b.period()};
  r.numbers["offset"] = {b.offset()};
  r.numbers["size"] = {double(b.initial_value().size())};
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
}

void SaveNoise(const GaussianNoiseSource& b, BlockRecipe& r) {
  // The registry's seed is a double: integers up to 2^53 only (BlockArguments::unsigned_integer).
  constexpr std::uint64_t kMaxSeed = std::uint64_t(1) << 53;
  if (b.seed() > kMaxSeed) {
    throw Error("BlockRegistry::Save: block '" + b.path_name() + "' (gaussian_noise) cannot be saved: its seed " +
                std::to_string(b.seed()) + " exceeds 2^53, the largest the parameter 'seed' (a double) holds exactly");
  }
  r.numbers["std"] = VectorParameter(b.std_dev());
  r.numbers["period"] = {b.period()};
  r.numbers["seed"] = {double(b.seed())};
  r.numbers["offset"] = {b.offset()};
  r.numbers["size"] = {double(b.size())};
}

void SaveLag(const FirstOrderLag& b, BlockRecipe& r) {
  r.numbers["tau"] = VectorParameter(b.tau());
  r.numbers["size"] = {double(b.size())};
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
  r.numbers["start_at_rest"] = {b.start_at_rest() ? 1.0 : 0.0};
}

void SaveProduct(const Product& b, BlockRecipe& r) { r.numbers["size"] = {double(b.size())}; }

void SaveLogger(const SignalLogger& b, BlockRecipe& r) {
  r.numbers["size"] = {double(b.size())};
  if (b.per_step()) return;  // no period (and so no offset): every step
  r.numbers["period"] = {b.period()};
  r.numbers["offset"] = {b.offset()};
}

}  // namespace

BlockRegistry BlockRegistry::WithPrimitiveBlocks() {
  BlockRegistry r;
  r.Register(
      "constant",
      BlockType::SavedAs<Constant>(
          {"y = value",
           {Req("value", "the output vector")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<Constant>(a.vector("value"), a.name());
           },
           {{"value", {1}}}},
          SaveConstant));
  const BlockType gain = {"y = K u (matrix) or y = k u (scalar)",
                          {Opt("k", "scalar gain"), Opt("size", "vector size for 'k' (default 1)"),
                           OptMatrix("matrix", "matrix gain K")},
                          MakeGain,
                          {{"k", {1}}}};
  r.Register("gain", BlockType::SavedAs<Gain>(gain, SaveGain));
  // Drake's name for the same block: an alias, not a second class (so no
  // saver: a Gain is saved as "gain").
  r.Register("matrix_gain", gain);
  r.Register(
      "adder",
      BlockType::SavedAs<Adder>(
          {"y = sum of signed inputs u0, u1, ...",
           {Req("size", "size of each input and of the output"),
            OptString("signs", "one '+' or '-' per input, e.g. \"+-\""),
            Opt("num_inputs", "number of inputs, all '+' (instead of 'signs')")},
           MakeAdder,
           {{"size", {1}}},
           {{"signs", "+-"}}},
          SaveAdder));
  r.Register(
      "integrator",
      BlockType::SavedAs<Integrator>(
          {"dx/dt = u, y = x",
           {Opt("size", "state size"), Opt("initial_value", "x(t0) (default zeros)")},
           MakeIntegrator,
           {{"size", {1}}}},
          SaveIntegrator));
  r.Register(
      "mux",
      BlockType::SavedAs<Mux>(
          {"y = [u0; u1; ...]",
           {Req("input_sizes", "size of each input")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<Mux>(a.integers("input_sizes"), a.name());
           },
           {{"input_sizes", {1, 2}}}},
          SaveMux));
  r.Register(
      "demux",
      BlockType::SavedAs<Demux>(
          {"splits u into y0, y1, ...",
           {Req("output_sizes", "size of each output"),
            Opt("input_size", "size of u (default: sum of output_sizes)")},
           MakeDemux,
           {{"output_sizes", {1, 2}}}},
          SaveDemux));
  r.Register(
      "saturation",
      BlockType::SavedAs<Saturation>(
          {"y = min(max(u, lower), upper)",
           {Req("lower", "lower limits"), Req("upper", "upper limits"),
            Opt("size", "size, when the limits are single numbers"),
            Opt("zero_crossings", "1 (default): witnesses where u reaches a finite limit")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             const auto [lower, upper] = Limits(a);
             return std::make_unique<Saturation>(lower, upper, a.name(),
                                                 a.flag("zero_crossings", true));
           },
           {{"lower", {-1}}, {"upper", {1}}}},
          SaveSaturation));
  r.Register(
      "range_stop",
      BlockType::SavedAs<RangeStop>(
          {"ends the run when an entry of u leaves [lower, upper] (the crossing is located)",
           {Req("lower", "lower limits (-inf: none)"), Req("upper", "upper limits (inf: none)"),
            Opt("size", "size, when the limits are single numbers")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             const auto [lower, upper] = Limits(a);
             return std::make_unique<RangeStop>(lower, upper, a.name());
           },
           {{"lower", {-1}}, {"upper", {1}}}},
          SaveLimits<RangeStop>));
  r.Register(
      "zero_order_hold",
      BlockType::SavedAs<ZeroOrderHold>(
          {"samples u at offset + k*period and holds it",
           {Req("period", "sample period > 0"), Opt("offset", "first sample time (default 0)"),
            Opt("size", "size"), Opt("initial_value", "output before the first sample")},
           MakeZoh,
           {{"period", {0.1}}, {"size", {1}}}},
          SaveZoh));
  r.Register(
      "gaussian_noise",
      BlockType::SavedAs<GaussianNoiseSource>(
          {"i.i.d. Gaussian samples at a period, zero-order held",
           {Req("std", "standard deviations"), Req("period", "sample period > 0"),
            Opt("seed", "integer seed (default 0)"), Opt("offset", "first sample time"),
            Opt("size", "size, when 'std' is a single number")},
           MakeNoise,
           {{"std", {1}}, {"period", {0.1}}}},
          SaveNoise));
  r.Register(
      "first_order_lag",
      BlockType::SavedAs<FirstOrderLag>(
          {"dx/dt = (u - x)/tau, y = x",
           {Req("tau", "time constants > 0"), Opt("size", "size, when 'tau' is a single number"),
            Opt("initial_value", "x(t0) (default zeros)"),
            Opt("start_at_rest", "1: start at x(t0) = u(t0)")},
           MakeLag,
           {{"tau", {1}}}},
          SaveLag));
  r.Register(
      "product",
      BlockType::SavedAs<Product>(
          {"y = u0 .* u1",
           {Req("size", "size of each input and of the output")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<Product>(a.integer("size"), a.name());
           },
           {{"size", {1}}}},
          SaveProduct));
  r.Register(
      "signal_logger",
      BlockType::SavedAs<SignalLogger>(
          {"records (t, u) every step, or at offset + k*period",
           {Req("size", "input size"), Opt("period", "log period (default: every step)"),
            Opt("offset", "first log time (default 0)")},
           MakeLogger,
           {{"size", {1}}}},
          SaveLogger));
  internal::RegisterLibraryBlocks(r);
  return r;
}

BlockRegistry& DefaultBlockRegistry() {
  static BlockRegistry registry = BlockRegistry::WithPrimitiveBlocks();
  return registry;
}

void RegisterBlock(const std::string& type, BlockType spec) {
  DefaultBlockRegistry().Register(type, std::move(spec));
}

std::unique_ptr<System> MakeBlock(const std::string& type, const std::string& name,
                                  const ParameterMap& numbers, const StringParameterMap& strings) {
  return DefaultBlockRegistry().Make(type, name, numbers, strings);
}

}  // namespace blockwork
