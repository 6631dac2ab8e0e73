// Registry entries of the blocks in blocks/lookup/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/lookup/lookup_table_1d.h>
#include <blockwork/blocks/lookup/lookup_table_2d.h>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

// "out_of_range" ("clamp", the default, or "extrapolate") and "zero_crossings" (default 1).
LookupTableOptions Options(const BlockArguments& a) {
  LookupTableOptions options;
  if (a.has("out_of_range")) {
    const std::string& mode = a.string("out_of_range");
    if (mode == "clamp") {
      options.out_of_range = LookupOutOfRange::kClamp;
    } else if (mode == "extrapolate") {
      options.out_of_range = LookupOutOfRange::kExtrapolate;
    } else {
      a.Fail("out_of_range", "is \"" + mode + "\"; valid values: \"clamp\", \"extrapolate\"");
    }
  }
  options.zero_crossings = a.flag("zero_crossings", true);
  return options;
}

Spec OutOfRangeSpec() {
  return Spec::OptionalString("out_of_range",
                              "\"clamp\" (default: hold the end value) or \"extrapolate\" (continue the end segment)");
}

}  // namespace

void RegisterLookupBlocks(BlockRegistry& registry) {
  registry.Register("lookup_table_1d",
                    {"y = f(u) entrywise, piecewise linear through (breakpoints, values)",
                     {Spec::Required("breakpoints", "strictly increasing, at least 2"),
                      Spec::Required("values", "f at each breakpoint"),
                      Spec::Optional("size", "entries of u and y (default 1), each through the same table"),
                      OutOfRangeSpec(), Spec::ZeroCrossings("at the breakpoints, where the slope jumps")},
                     [](const BlockArguments& a) -> std::unique_ptr<System> {
                       return std::make_unique<LookupTable1D>(a.vector("breakpoints"), a.vector("values"), a.name(),
                                                              Options(a), a.integer("size", 1));
                     },
                     {{"breakpoints", {0, 1}}, {"values", {0, 1}}}});
  registry.Register("lookup_table_2d",
                    {"y = f(u0, u1), bilinear on the grid breakpoints0 x breakpoints1",
                     {Spec::Required("breakpoints0", "grid along u0 (the table's rows), strictly increasing, >= 2"),
                      Spec::Required("breakpoints1", "grid along u1 (the table's columns), strictly increasing, >= 2"),
                      Spec::RequiredMatrix("table", "f on the grid: rows = breakpoints0, columns = breakpoints1"),
                      OutOfRangeSpec(), Spec::ZeroCrossings("at the breakpoints, where the slope jumps")},
                     [](const BlockArguments& a) -> std::unique_ptr<System> {
                       return std::make_unique<LookupTable2D>(a.vector("breakpoints0"), a.vector("breakpoints1"),
                                                              a.matrix("table"), a.name(), Options(a));
                     },
                     {{"breakpoints0", {0, 1}}, {"breakpoints1", {0, 1}}, {"table", {2, 2, 0, 1, 1, 2}}}});
}

}  // namespace blockwork::internal
