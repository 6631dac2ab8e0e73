// Every block the registry builds evaluates without touching the heap: its
// outputs, derivatives, discrete updates and witness values, on its own
// context with every input fixed (the hot path of a run).
#include <blockwork/blocks/block_registry.h>
#include <blockwork/framework/leaf_system.h>

#include "support/allocation_counter.h"

#include <gtest/gtest.h>

#include <set>

namespace blockwork {
namespace {

TEST(RegistryBlocks, EvaluateWithoutAllocating) {
  // The logger appends to its log: growing it is its job.
  const std::set<std::string> allocates_by_design = {"signal_logger"};
  const BlockRegistry registry = BlockRegistry::WithPrimitiveBlocks();
  int checked = 0;
  for (const std::string& type : registry.type_names()) {
    if (allocates_by_design.count(type)) continue;
    const BlockType& spec = registry.Get(type);
    const std::unique_ptr<System> block = registry.Make(type, "b", spec.example_numbers, spec.example_strings);
    const auto& leaf = static_cast<const LeafSystem&>(*block);
    auto context = block->CreateDefaultContext();
    for (int i = 0; i < block->num_input_ports(); ++i)
      context->FixInputPortValue(InputPortIndex(i), Vector::Constant(block->get_input_port(InputPortIndex(i)).size(), 0.3));
    std::vector<Vector> outputs;
    for (int i = 0; i < block->num_output_ports(); ++i)
      outputs.emplace_back(block->get_output_port(OutputPortIndex(i)).size());
    Vector xdot(block->num_continuous_states()), next(block->num_discrete_states());
    auto evaluate = [&] {
      for (int i = 0; i < block->num_output_ports(); ++i)
        block->CalcOutput(*context, OutputPortIndex(i), outputs[static_cast<std::size_t>(i)]);
      if (xdot.size() > 0) block->CalcTimeDerivatives(*context, xdot);
      if (next.size() > 0) leaf.CalcDiscreteUpdate(*context, next);
      for (int w = 0; w < static_cast<int>(leaf.witness_functions().size()); ++w) leaf.CalcWitnessValue(*context, w);
    };
    evaluate();  // the first evaluation may size what it keeps
    EXPECT_EQ(test::CountAllocations(evaluate), 0) << type;
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

}  // namespace
}  // namespace blockwork
