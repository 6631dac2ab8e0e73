#include <blockwork/blocks/block_registry.h>

#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/first_order_lag.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/gaussian_noise_source.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/framework/context.h>
#include <blockwork/framework/leaf_system.h>

#include "block_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(BlockRegistry, ListsThePrimitiveAndLibraryTypes) {
  // The primitives of blocks/ and the block library of its group folders
  // (docs/blocks.md lists each with its ports and parameters).
  const std::vector<std::string> expected = {
      "abs",          "adder",           "affine_system",       "backlash",        "clock",
      "constant",     "dead_zone",       "demux",               "discrete_derivative", "discrete_integrator",
      "discrete_pid", "discrete_time_delay", "first_order_lag", "gain",            "gaussian_noise",
      "integrator",   "linear_system",   "lookup_table_1d",     "lookup_table_2d", "matrix_gain",
      "min_max",      "mux",             "pid_controller",      "product",         "pulse_generator",
      "quantizer",    "ramp",            "range_stop",          "rate_limiter",    "relay",
      "saturation",   "sign",            "signal_logger",       "sine",            "step",
      "switch",       "trajectory_source", "transfer_function", "unit_delay",      "wrap_to_range",
      "zero_order_hold"};
  EXPECT_EQ(BlockRegistry::WithPrimitiveBlocks().type_names(), expected);
  for (const std::string& type : expected) EXPECT_TRUE(DefaultBlockRegistry().Has(type)) << type;
  EXPECT_THAT(DefaultBlockRegistry().Describe("gain"), HasSubstr("k (numbers, optional): scalar gain"));
}

TEST(BlockRegistry, DescribeListsThePortsOfTheExampleBlock) {
  const BlockRegistry& r = DefaultBlockRegistry();
  EXPECT_THAT(r.Describe("gain"), HasSubstr("  ports, as built with k = 1:\n"
                                            "    input u (size 1)\n"
                                            "    output y (size 1) reads u\n"));
  EXPECT_THAT(r.Describe("adder"), HasSubstr("  ports, as built with size = 1, signs = \"+-\":\n"
                                             "    input u0 (size 1)\n"
                                             "    input u1 (size 1)\n"
                                             "    output y (size 1) reads u0, u1\n"));
  EXPECT_EQ(r.Describe("integrator"),
            "integrator: dx/dt = u, y = x\n"
            "  size (numbers, optional): state size\n"
            "  initial_value (numbers, optional): x(t0) (default zeros)\n"
            "  ports, as built with size = 1:\n"
            "    input u (size 1)\n"
            "    output y (size 1) reads no input\n");
  EXPECT_THAT(r.Describe("demux"), HasSubstr("  ports, as built with output_sizes = [1, 2]:\n"
                                             "    input u (size 3)\n"
                                             "    output y0 (size 1) reads u\n"
                                             "    output y1 (size 2) reads u\n"));
  EXPECT_THAT(r.Describe("constant"), HasSubstr("  ports, as built with value = 1:\n"
                                                "    output y (size 1) reads no input\n"));
  // Every primitive type's example builds.
  for (const std::string& type : r.type_names()) {
    if (!BlockRegistry::WithPrimitiveBlocks().Has(type)) continue;
    EXPECT_THAT(r.Describe(type), HasSubstr("  ports, as built with ")) << r.Describe(type);
  }
}

TEST(BlockRegistry, BuildsEachPrimitiveWithItsPorts) {
  struct Case {
    std::string type;
    ParameterMap numbers;
    StringParameterMap strings;
    int inputs, outputs, out_size, xc, xd;
  };
  const std::vector<Case> cases = {
      {"constant", {{"value", {1, 2, 3}}}, {}, 0, 1, 3, 0, 0},
      {"gain", {{"k", {2}}, {"size", {4}}}, {}, 1, 1, 4, 0, 0},
      {"gain", {{"matrix", {2, 3, 1, 2, 3, 4, 5, 6}}}, {}, 1, 1, 2, 0, 0},
      {"matrix_gain", {{"matrix", MatrixParameter((Matrix(3, 2) << 1, 2, 3, 4, 5, 6).finished())}}, {}, 1, 1, 3, 0, 0},
      {"adder", {{"size", {2}}}, {{"signs", "+-+"}}, 3, 1, 2, 0, 0},
      {"adder", {{"size", {1}}, {"num_inputs", {2}}}, {}, 2, 1, 1, 0, 0},
      {"integrator", {{"size", {3}}}, {}, 1, 1, 3, 3, 0},
      {"integrator", {{"initial_value", {1, 2}}}, {}, 1, 1, 2, 2, 0},
      {"mux", {{"input_sizes", {1, 2}}}, {}, 2, 1, 3, 0, 0},
      {"demux", {{"output_sizes", {1, 2}}}, {}, 1, 2, 1, 0, 0},
      {"saturation", {{"lower", {-1}}, {"upper", {1}}, {"size", {3}}}, {}, 1, 1, 3, 0, 0},
      {"zero_order_hold", {{"period", {0.1}}, {"size", {2}}}, {}, 1, 1, 2, 0, 2},
      {"gaussian_noise", {{"std", {0.05}}, {"period", {1e-3}}, {"size", {2}}, {"seed", {7}}}, {}, 0, 1, 2, 0, 2},
      {"first_order_lag", {{"tau", {0.1, 0.2}}}, {}, 1, 1, 2, 2, 0},
      {"product", {{"size", {2}}}, {}, 2, 1, 2, 0, 0},
      {"signal_logger", {{"size", {2}}, {"period", {0.01}}}, {}, 1, 0, 0, 0, 0},
  };
  for (const Case& c : cases) {
    auto block = MakeBlock(c.type, "b", c.numbers, c.strings);
    ASSERT_NE(block, nullptr) << c.type;
    EXPECT_EQ(block->name(), "b");
    EXPECT_EQ(block->num_input_ports(), c.inputs) << c.type;
    EXPECT_EQ(block->num_output_ports(), c.outputs) << c.type;
    if (c.outputs > 0) {
      EXPECT_EQ(block->get_output_port(OutputPortIndex(0)).size(), c.out_size) << c.type;
    }
    EXPECT_EQ(block->num_continuous_states(), c.xc) << c.type;
    EXPECT_EQ(block->num_discrete_states(), c.xd) << c.type;
  }
}

TEST(BlockRegistry, ParametersReachTheBlock) {
  auto gain = MakeBlock("gain", "g", {{"matrix", {2, 3, 1, 2, 3, 4, 5, 6}}});
  auto ctx = gain->CreateDefaultContext();
  ctx->FixInputPortValue(InputPortIndex(0), Vec({1.0, 0.0, 0.0}));
  EXPECT_EQ(gain->get_output_port().Eval(*ctx), Vec({1.0, 4.0}));  // row-major: first column is [1, 4]
  auto adder = MakeBlock("adder", "a", {{"size", {1}}}, {{"signs", "-+"}});
  EXPECT_EQ(static_cast<const Adder&>(*adder).signs(), "-+");
  auto zoh = MakeBlock("zero_order_hold", "z", {{"period", {0.2}}, {"offset", {0.1}}, {"initial_value", {5}}});
  EXPECT_EQ(static_cast<const ZeroOrderHold&>(*zoh).offset(), 0.1);
  EXPECT_EQ(zoh->CreateDefaultContext()->discrete_state(), Vec({5.0}));
  auto noise = MakeBlock("gaussian_noise", "n", {{"std", {0.05}}, {"period", {1e-3}}, {"seed", {99}}});
  EXPECT_EQ(static_cast<const GaussianNoiseSource&>(*noise).seed(), 99u);
  auto lag = MakeBlock("first_order_lag", "l", {{"tau", {0.5}}, {"size", {2}}, {"start_at_rest", {1}}});
  EXPECT_TRUE(static_cast<const FirstOrderLag&>(*lag).start_at_rest());
  auto logger = MakeBlock("signal_logger", "log", {{"size", {1}}});
  EXPECT_TRUE(static_cast<const SignalLogger&>(*logger).per_step());
}

TEST(BlockRegistry, ErrorsNameTheProblem) {
  EXPECT_THAT(ErrorOf([] { MakeBlock("gian", "g", {}); }),
              HasSubstr("MakeBlock: unknown block type 'gian'; valid types: 'abs', 'adder', 'affine_system'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("product", "p", {}); }),
              HasSubstr("MakeBlock('product', 'p'): missing parameter 'size'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("product", "p", {{"size", {1}}, {"sise", {2}}}); }),
              HasSubstr("MakeBlock('product', 'p'): unknown parameter 'sise'; valid parameters: 'size'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("adder", "a", {{"size", {1}}, {"signs", {1}}}); }),
              HasSubstr("MakeBlock('adder', 'a'): parameter 'signs' must be a string"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("product", "p", {}, {{"size", "2"}}); }),
              HasSubstr("MakeBlock('product', 'p'): parameter 'size' must be a list of numbers"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("product", "p", {{"size", {2.5}}}); }),
              HasSubstr("MakeBlock('product', 'p'): parameter 'size' is 2.5; expected an integer"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("product", "p", {{"size", {1, 2}}}); }),
              HasSubstr("parameter 'size' has 2 numbers; expected exactly one"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("adder", "a", {{"size", {1}}}); }),
              HasSubstr("MakeBlock('adder', 'a'): parameter 'signs' is missing (give 'signs'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gain", "g", {{"k", {1}}, {"matrix", {1}}}); }),
              HasSubstr("parameter 'matrix' cannot be given together with 'k'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gain", "g", {{"matrix", {2, 2, 1, 2, 3}}}); }),
              HasSubstr("MakeBlock('gain', 'g'): parameter 'matrix' is 2x2 with 3 entries; expected rows*cols = 4"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gain", "g", {{"matrix", {2.5, 1, 1}}}); }),
              HasSubstr("parameter 'matrix' needs rows (an integer in 1.."));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gain", "g", {{"matrix", {1}}}); }),
              HasSubstr("parameter 'matrix' needs cols (an integer in 1.."));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gain", "g", {{"matrix", {1, 1, 2}}, {"size", {1}}}); }),
              HasSubstr("parameter 'size' goes with 'k', not 'matrix'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("saturation", "s", {{"lower", {0, 0}}, {"upper", {1, 1, 1}}}); }),
              HasSubstr("parameter 'lower' has 2 numbers; expected 1 or 3"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("gaussian_noise", "n", {{"std", {1}}, {"period", {1}}, {"seed", {-1}}}); }),
              HasSubstr("parameter 'seed' is -1; expected an integer in [0, 2^53]"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("first_order_lag", "l", {{"tau", {1}}, {"start_at_rest", {2}}}); }),
              HasSubstr("parameter 'start_at_rest' is 2; expected 0 or 1"));
  // The block's own validation still applies.
  EXPECT_THAT(ErrorOf([] { MakeBlock("zero_order_hold", "z", {{"period", {-1}}, {"size", {1}}}); }),
              HasSubstr("ZeroOrderHold 'z': parameter 'period' is -1; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("adder", "a", {{"size", {1}}}, {{"signs", "+x"}}); }),
              HasSubstr("Adder 'a': parameter 'signs' is \"+x\""));
}

class Doubler final : public LeafSystem {
 public:
  Doubler(std::string name, int size) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", size);
    DeclareVectorOutputPort("y", size, Feedthrough::On({u_}),
                            [this](const Context& c, VectorRef y) { y = 2.0 * c.input(u_); });
  }

 private:
  InputPortIndex u_;
};

BlockType DoublerType() {
  return {"y = 2 u",
          {{"size", BlockParameterSpec::Kind::kNumbers, true, "size"}},
          [](const BlockArguments& a) -> std::unique_ptr<System> {
            return std::make_unique<Doubler>(a.name(), a.integer("size"));
          }};
}

TEST(BlockRegistry, OtherLibrariesRegisterTheirBlocks) {
  BlockRegistry registry;
  registry.Register("doubler", DoublerType());
  auto d = registry.Make("doubler", "dbl", {{"size", {2}}});
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue(InputPortIndex(0), Vec({1.0, -3.0}));
  EXPECT_EQ(d->get_output_port().Eval(*ctx), Vec({2.0, -6.0}));
  EXPECT_THAT(ErrorOf([&] { registry.Register("doubler", DoublerType()); }),
              HasSubstr("BlockRegistry::Register: type 'doubler' is already registered"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("gain", "g", {}); }), HasSubstr("valid types: 'doubler'"));
  EXPECT_THAT(ErrorOf([&] { registry.Register("empty", BlockType{}); }),
              HasSubstr("BlockRegistry::Register('empty'): no factory"));
  // Describe: without an example a type that needs parameters lists no
  // ports and says why; with one, the example's ports.
  EXPECT_THAT(registry.Describe("doubler"),
              HasSubstr("  ports: not listed (building with the defaults failed: MakeBlock('doubler', "
                        "'example'): missing parameter 'size' (size))\n"));
  BlockType with_example = DoublerType();
  with_example.example_numbers = {{"size", {2}}};
  registry.Register("doubler2", std::move(with_example));
  EXPECT_EQ(registry.Describe("doubler2"),
            "doubler2: y = 2 u\n"
            "  size (numbers, required): size\n"
            "  ports, as built with size = 2:\n"
            "    input u (size 2)\n"
            "    output y (size 2) reads u\n");
  // The default registry, as the robot library would use it.
  if (!DefaultBlockRegistry().Has("test_doubler")) RegisterBlock("test_doubler", DoublerType());
  EXPECT_EQ(MakeBlock("test_doubler", "d2", {{"size", {3}}})->get_output_port().size(), 3);
}

// Every primitive type with a size, built by name with a size of -1, 2^20 + 1,
// 10^9 or 2^31 - 1: a named error before anything that size is allocated,
// never an Eigen assertion or std::bad_alloc.
TEST(BlockRegistry, AbsurdSizesByNameAreNamedErrors) {
  const BlockRegistry registry = BlockRegistry::WithPrimitiveBlocks();
  int checked = 0;
  for (const std::string& type : registry.type_names()) {
    const BlockType& spec = registry.Get(type);
    bool has_size = false;
    for (const auto& p : spec.parameters) has_size = has_size || p.key == "size";
    if (!has_size) continue;
    for (double size : {-1.0, 1048577.0, 1e9, 2147483647.0}) {
      ParameterMap numbers = spec.example_numbers;
      numbers["size"] = {size};
      std::string error = "(no error)";
      try {
        registry.Make(type, "b", numbers, spec.example_strings);
      } catch (const Error& e) {
        error = e.what();
      } catch (const std::exception& e) {
        error = std::string("not a blockwork::Error: ") + e.what();
      }
      EXPECT_THAT(error, HasSubstr("'b'")) << type << " size " << size << ": " << error;
      EXPECT_THAT(error, ::testing::AnyOf(HasSubstr("parameter 'size'"), HasSubstr("would need"),
                                          HasSubstr("(limits::kMaxVectorSize)"), HasSubstr("expected a size")))
          << type << " size " << size << ": " << error;
    }
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace blockwork
