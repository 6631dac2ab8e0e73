// SaveDiagram round trip on random diagrams (fixed seeds): a random nested
// diagram of RandomBlock leaves (tests/randomized/random_diagram.h) built in
// C++, saved through a registry that knows a "random_block" type, read back
// and built must be the same diagram: the same leaves in the same order with
// the same descriptions, the same connections and exports, and bit for bit
// the same outputs, derivatives and simulated state. The root (no inputs) and
// every sub-diagram on its own (inputs fixed to random values) are checked.
#include <blockwork/io/diagram_file.h>

#include <blockwork/framework/simulator.h>

#include "randomized/random_diagram.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

namespace blockwork::io {
namespace {

using test::RandomBlock;
using test::RandomBlockSpec;

// ---- the "random_block" type ------------------------------------------------------

// Parameters (all numbers): in_sizes, out_sizes, feedthrough (n_out x n_in
// mask, row-major: 1 where output j reads input i), weights (n_out x n_in,
// row-major), offsets and state_gain (n_out), num_states, decay
// (num_states), input_gain. The spec's group is structure, not a parameter.
std::unique_ptr<System> MakeRandomBlock(const BlockArguments& a) {
  RandomBlockSpec s;
  s.in_sizes = a.integers("in_sizes");
  s.out_sizes = a.integers("out_sizes");
  const std::size_t n_in = s.in_sizes.size(), n_out = s.out_sizes.size();
  const std::vector<int> mask = a.integers("feedthrough");
  const std::vector<double>& weights = a.numbers("weights");
  if (mask.size() != n_in * n_out) a.Fail("feedthrough", "must have n_out * n_in entries");
  if (weights.size() != n_in * n_out) a.Fail("weights", "must have n_out * n_in entries");
  s.feedthrough.resize(n_out);
  s.weights.assign(n_out, std::vector<double>(n_in));
  for (std::size_t j = 0; j < n_out; ++j) {
    for (std::size_t i = 0; i < n_in; ++i) {
      if (mask[j * n_in + i] != 0) s.feedthrough[j].push_back(static_cast<int>(i));
      s.weights[j][i] = weights[j * n_in + i];
    }
  }
  s.offsets = a.numbers("offsets");
  s.state_gain = a.numbers("state_gain");
  if (s.offsets.size() != n_out || s.state_gain.size() != n_out) a.Fail("offsets", "and state_gain must have n_out entries");
  s.num_states = a.integer("num_states");
  s.decay = a.numbers("decay");
  if (static_cast<int>(s.decay.size()) != s.num_states) a.Fail("decay", "must have num_states entries");
  s.input_gain = a.scalar("input_gain");
  return std::make_unique<RandomBlock>(s, a.name());
}

void SaveRandomBlock(const RandomBlock& block, BlockRecipe& recipe) {
  const RandomBlockSpec& s = block.spec();
  auto numbers = [](const std::vector<int>& v) { return std::vector<double>(v.begin(), v.end()); };
  std::vector<double> mask, weights;
  for (std::size_t j = 0; j < s.out_sizes.size(); ++j) {
    for (std::size_t i = 0; i < s.in_sizes.size(); ++i) {
      const auto& ft = s.feedthrough[j];
      mask.push_back(std::find(ft.begin(), ft.end(), static_cast<int>(i)) != ft.end() ? 1.0 : 0.0);
      weights.push_back(s.weights[j][i]);
    }
  }
  recipe.numbers = {{"in_sizes", numbers(s.in_sizes)},
                    {"out_sizes", numbers(s.out_sizes)},
                    {"feedthrough", mask},
                    {"weights", weights},
                    {"offsets", s.offsets},
                    {"state_gain", s.state_gain},
                    {"num_states", {static_cast<double>(s.num_states)}},
                    {"decay", s.decay},
                    {"input_gain", {s.input_gain}}};
}

// The standard types plus "random_block" (BlockRegistry is a value: the copy
// leaves the standard registry as it is).
const BlockRegistry& TestRegistry() {
  static const BlockRegistry registry = [] {
    BlockRegistry r = StandardBlockRegistry();
    BlockType type;
    type.description = "RandomBlock of tests/randomized/random_diagram.h";
    for (const char* key : {"in_sizes", "out_sizes", "feedthrough", "weights", "offsets", "state_gain", "num_states",
                            "decay", "input_gain"}) {
      type.parameters.push_back(BlockParameterSpec::Required(key, key));
    }
    type.factory = MakeRandomBlock;
    r.Register("random_block", BlockType::SavedAs<RandomBlock>(type, SaveRandomBlock));
    return r;
  }();
  return registry;
}

// ---- comparisons ------------------------------------------------------------------

bool SameBits(const double* a, const double* b, Eigen::Index n) {
  return n == 0 || std::memcmp(a, b, sizeof(double) * static_cast<std::size_t>(n)) == 0;
}
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && SameBits(a.data(), b.data(), static_cast<Eigen::Index>(a.size()));
}

void ExpectSameSpec(const RandomBlockSpec& a, const RandomBlockSpec& b, const std::string& path) {
  EXPECT_EQ(a.in_sizes, b.in_sizes) << path;
  EXPECT_EQ(a.out_sizes, b.out_sizes) << path;
  EXPECT_EQ(a.feedthrough, b.feedthrough) << path;
  ASSERT_EQ(a.weights.size(), b.weights.size()) << path;
  for (std::size_t j = 0; j < a.weights.size(); ++j) EXPECT_TRUE(SameBits(a.weights[j], b.weights[j])) << path;
  EXPECT_TRUE(SameBits(a.offsets, b.offsets)) << path;
  EXPECT_TRUE(SameBits(a.state_gain, b.state_gain)) << path;
  EXPECT_EQ(a.num_states, b.num_states) << path;
  EXPECT_TRUE(SameBits(a.decay, b.decay)) << path;
  EXPECT_TRUE(SameBits(&a.input_gain, &b.input_gain, 1)) << path;
}

std::string PortName(const OutputPort& p) { return p.system().name() + "." + p.name(); }
std::string PortName(const InputPort& p) { return p.system().name() + "." + p.name(); }

// Same children in the same order (leaves with equal specs), the same
// connections in order, the same exports, recursively; `leaves` collects the
// leaf paths in order.
void ExpectSameStructure(const Diagram& a, const Diagram& b, const std::string& path, std::vector<std::string>& leaves) {
  ASSERT_EQ(a.name(), b.name()) << path;
  ASSERT_EQ(a.num_subsystems(), b.num_subsystems()) << path;
  for (int i = 0; i < a.num_subsystems(); ++i) {
    const System& x = a.subsystem(i);
    const System& y = b.subsystem(i);
    const std::string child = path.empty() ? x.name() : path + "/" + x.name();
    ASSERT_EQ(x.name(), y.name()) << path;
    ASSERT_EQ(x.is_diagram(), y.is_diagram()) << child;
    if (x.is_diagram()) {
      ExpectSameStructure(static_cast<const Diagram&>(x), static_cast<const Diagram&>(y), child, leaves);
      continue;
    }
    const auto* rx = dynamic_cast<const RandomBlock*>(&x);
    const auto* ry = dynamic_cast<const RandomBlock*>(&y);
    ASSERT_TRUE(rx != nullptr && ry != nullptr) << child;
    ExpectSameSpec(rx->spec(), ry->spec(), child);
    leaves.push_back(child);
  }
  ASSERT_EQ(a.connections().size(), b.connections().size()) << path;
  for (std::size_t k = 0; k < a.connections().size(); ++k) {
    EXPECT_EQ(PortName(*a.connections()[k].from), PortName(*b.connections()[k].from)) << path;
    EXPECT_EQ(PortName(*a.connections()[k].to), PortName(*b.connections()[k].to)) << path;
  }
  ASSERT_EQ(a.exported_inputs().size(), b.exported_inputs().size()) << path;
  for (std::size_t k = 0; k < a.exported_inputs().size(); ++k) {
    const Diagram::ExportedInput& x = a.exported_inputs()[k];
    const Diagram::ExportedInput& y = b.exported_inputs()[k];
    EXPECT_EQ(x.name, y.name) << path;
    ASSERT_EQ(x.targets.size(), y.targets.size()) << path << "." << x.name;
    for (std::size_t t = 0; t < x.targets.size(); ++t) EXPECT_EQ(PortName(*x.targets[t]), PortName(*y.targets[t])) << path;
  }
  ASSERT_EQ(a.exported_outputs().size(), b.exported_outputs().size()) << path;
  for (std::size_t k = 0; k < a.exported_outputs().size(); ++k) {
    EXPECT_EQ(a.exported_outputs()[k].name, b.exported_outputs()[k].name) << path;
    EXPECT_EQ(PortName(*a.exported_outputs()[k].source), PortName(*b.exported_outputs()[k].source)) << path;
  }
}

// A context of `d` at time t with every leaf's state and every diagram input
// drawn from `seed` (the same draws for two equal diagrams).
std::unique_ptr<Context> RandomContext(const Diagram& d, const std::vector<std::string>& leaves, double t,
                                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  auto ctx = d.CreateDefaultContext();
  ctx->SetTime(t);
  for (const std::string& leaf : leaves) {
    VectorMap x = ctx->GetMutableSubsystemContext(d.GetSystemByPath(leaf)).get_mutable_continuous_state();
    for (Eigen::Index r = 0; r < x.size(); ++r) x(r) = value(rng);
  }
  for (int i = 0; i < d.num_input_ports(); ++i) {
    Vector u(d.get_input_port(InputPortIndex(i)).size());
    for (Eigen::Index r = 0; r < u.size(); ++r) u(r) = value(rng);
    ctx->FixInputPortValue(InputPortIndex(i), u);
  }
  return ctx;
}

// Outputs of every leaf and of the diagram, derivatives, and the state after
// a short simulation: bit for bit the same.
void ExpectSameNumbers(const Diagram& a, const Diagram& b, const std::vector<std::string>& leaves, std::uint64_t seed,
                       const std::string& what) {
  std::mt19937_64 rng(seed);
  const double t = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
  auto ca = RandomContext(a, leaves, t, seed + 1);
  auto cb = RandomContext(b, leaves, t, seed + 1);
  for (const std::string& path : leaves) {
    const System& la = a.GetSystemByPath(path);
    const System& lb = b.GetSystemByPath(path);
    for (int j = 0; j < la.num_output_ports(); ++j) {
      const ConstVectorMap ya = la.get_output_port(OutputPortIndex(j)).Eval(ca->GetSubsystemContext(la));
      const ConstVectorMap yb = lb.get_output_port(OutputPortIndex(j)).Eval(cb->GetSubsystemContext(lb));
      ASSERT_EQ(ya.size(), yb.size()) << what << ": " << path;
      EXPECT_TRUE(SameBits(ya.data(), yb.data(), ya.size())) << what << ": " << path << ".y" << j;
    }
  }
  for (int j = 0; j < a.num_output_ports(); ++j) {
    const ConstVectorMap ya = a.get_output_port(OutputPortIndex(j)).Eval(*ca);
    const ConstVectorMap yb = b.get_output_port(OutputPortIndex(j)).Eval(*cb);
    EXPECT_TRUE(SameBits(ya.data(), yb.data(), ya.size())) << what << ": output " << j;
  }
  ASSERT_EQ(a.num_continuous_states(), b.num_continuous_states()) << what;
  Vector da(a.num_continuous_states()), db(b.num_continuous_states());
  a.CalcTimeDerivatives(*ca, da);
  b.CalcTimeDerivatives(*cb, db);
  EXPECT_TRUE(SameBits(da.data(), db.data(), da.size())) << what << ": derivatives";
  if (a.num_continuous_states() == 0) return;
  Simulator sa(a, std::move(ca));
  Simulator sb(b, std::move(cb));
  sa.AdvanceTo(t + 0.25);
  sb.AdvanceTo(t + 0.25);
  const ConstVectorMap xa = sa.get_context().continuous_state();
  const ConstVectorMap xb = sb.get_context().continuous_state();
  EXPECT_TRUE(SameBits(xa.data(), xb.data(), xa.size())) << what << ": state after the simulation";
  EXPECT_EQ(sa.stats().steps, sb.stats().steps) << what;
}

// Saves `d` (SaveDiagram, and DescribeDiagram + FormatDiagramFile: the same
// text), reads it back with the test registry and compares.
void ExpectRoundTrip(const Diagram& d, std::uint64_t seed, const std::string& what, const std::string& file) {
  SaveDiagram(d, file, TestRegistry());
  DiagramFile described;
  described.diagram = DescribeDiagram(d, TestRegistry());
  const std::string text = FormatDiagramFile(described, TestRegistry());
  std::ifstream in(file);
  std::stringstream saved;
  saved << in.rdbuf();
  ASSERT_EQ(saved.str(), text) << what;
  const BuiltDiagram loaded = BuildDiagram(ParseDiagramFile(text, what, TestRegistry()), TestRegistry());
  std::vector<std::string> leaves;
  ExpectSameStructure(d, *loaded.diagram, "", leaves);
  if (::testing::Test::HasFatalFailure()) return;
  ExpectSameNumbers(d, *loaded.diagram, leaves, seed, what);
  // Reading back what was read gives the same text: nothing is lost or added on the way.
  DiagramFile again;
  again.diagram = DescribeDiagram(*loaded.diagram, TestRegistry());
  EXPECT_EQ(FormatDiagramFile(again, TestRegistry()), text) << what;
}

std::string TempFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("blockwork_randomized_save_" + name)).string();
}

TEST(RandomizedSave, RandomDiagramsRoundTripBitForBit) {
  constexpr int kCases = 150;
  const std::string file = TempFile(std::to_string(::getpid()) + ".yaml");
  int built = 0, sub_diagrams = 0, states = 0;
  for (int seed = 1; seed <= kCases; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    const test::RandomDiagramSpec spec = test::MakeRandomDiagram(rng, 10, 4);
    test::RandomDiagramBuilder builder(spec);
    std::unique_ptr<Diagram> d;
    try {
      d = builder.Build();
    } catch (const Error&) {
      continue;  // an algebraic loop: nothing to save
    }
    ++built;
    states += d->num_continuous_states() > 0;
    ExpectRoundTrip(*d, seed, "seed " + std::to_string(seed), file);
    for (int g = 1; g < static_cast<int>(spec.groups.size()); ++g) {
      if (builder.group(g) == nullptr) continue;
      ++sub_diagrams;
      ExpectRoundTrip(*builder.group(g), 1000 * seed + g, "seed " + std::to_string(seed) + " g" + std::to_string(g), file);
    }
    if (HasFailure()) break;  // one seed's report is enough
  }
  std::filesystem::remove(file);
  // The draw must exercise what the test is about.
  EXPECT_GE(built, kCases / 3);
  EXPECT_GE(sub_diagrams, kCases / 2);
  EXPECT_GE(states, built / 2);
}

TEST(RandomizedSave, UnregisteredBlockIsANamedError) {
  RandomBlockSpec s;
  s.in_sizes = {};
  s.out_sizes = {1};
  s.feedthrough = {{}};
  s.weights = {{}};
  s.offsets = {0.5};
  s.state_gain = {0.0};
  DiagramBuilder inner("inner");
  inner.AddSystem(std::make_unique<RandomBlock>(s, "b0"));
  inner.ExportOutput(inner.GetOutputPortByName("b0.y0"), "y");
  DiagramBuilder top("top");
  const Diagram* inner_built = top.AddSystem(inner.Build());
  top.ExportOutput(inner_built->get_output_port("y"), "y");
  const std::unique_ptr<Diagram> d = top.Build();
  const std::string file = TempFile("unregistered_" + std::to_string(::getpid()) + ".yaml");
  std::filesystem::remove(file);
  try {
    SaveDiagram(*d, file);  // the standard registry has no type for RandomBlock
    FAIL() << "SaveDiagram saved a block no registered type saves";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'top/inner/b0'"), std::string::npos) << message;
    EXPECT_NE(message.find("RandomBlock"), std::string::npos) << message;
    EXPECT_NE(message.find("cannot be saved"), std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(file)) << "a failed save left a file";
  // With the type registered the same diagram saves and reads back.
  SaveDiagram(*d, file, TestRegistry());
  const BuiltDiagram loaded = BuildDiagram(LoadDiagramFile(file, {}, TestRegistry()), TestRegistry());
  std::filesystem::remove(file);
  auto ctx = loaded.diagram->CreateDefaultContext();
  EXPECT_EQ(loaded.diagram->get_output_port("y").Eval(*ctx)(0), 0.5);  // offset + tanh(0)
}

}  // namespace
}  // namespace blockwork::io
