// Registry entries of the blocks in blocks/lookup/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/lookup/lookup_table_1d.h>
#include <blockwork/blocks/lookup/lookup_table_2d.h>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

// The registry's name of an out_of_range mode, read by Options and written by SaveOptions.
const char* OutOfRangeName(LookupOutOfRange mode) {
  return mode == LookupOutOfRange::kClamp ? "clamp" : "extrapolate";
}

// "out_of_range" ("clamp", the default, or "extrapolate") and "zero_crossings" (default 1).
LookupTableOptions Options(const BlockArguments& a) {
  LookupTableOptions options;
  if (a.has("out_of_range")) {
    const std::string& mode = a.string("out_of_range");
    if (mode == OutOfRangeName(LookupOutOfRange::kClamp)) {
      options.out_of_range = LookupOutOfRange::kClamp;
    } else if (mode == OutOfRangeName(LookupOutOfRange::kExtrapolate)) {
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

// "out_of_range" and "zero_crossings" of either table, as Options reads them.
template <class Table>
void SaveOptions(const Table& b, BlockRecipe& r) {
  r.strings["out_of_range"] = OutOfRangeName(b.out_of_range());
  r.numbers["zero_crossings"] = {b.zero_crossings() ? 1.0 : 0.0};
}

void Save1D(const LookupTable1D& b, BlockRecipe& r) {
  r.numbers["breakpoints"] = VectorParameter(b.breakpoints());
  r.numbers["values"] = VectorParameter(b.values());
  r.numbers["size"] = {double(b.size())};
  SaveOptions(b, r);
}

void Save2D(const LookupTable2D& b, BlockRecipe& r) {
  r.numbers["breakpoints0"] = VectorParameter(b.breakpoints0());
  r.numbers["breakpoints1"] = VectorParameter(b.breakpoints1());
  r.numbers["table"] = MatrixParameter(b.table());
  SaveOptions(b, r);
}

}  // namespace

void RegisterLookupBlocks(BlockRegistry& registry) {
  registry.Register(
      "lookup_table_1d",
      BlockType::SavedAs<LookupTable1D>(
          {"y = f(u) entrywise, piecewise linear through (breakpoints, values)",
           {Spec::Required("breakpoints", "strictly increasing, at least 2"),
            Spec::Required("values", "f at each breakpoint"),
            Spec::Optional("size", "entries of u and y (default 1), each through the same table"),
            OutOfRangeSpec(), Spec::ZeroCrossings("at the breakpoints, where the slope jumps")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<LookupTable1D>(a.vector("breakpoints"), a.vector("values"), a.name(),
                                                    Options(a), a.integer("size", 1));
           },
           {{"breakpoints", {0, 1}}, {"values", {0, 1}}}},
          Save1D));
  registry.Register(
      "lookup_table_2d",
      BlockType::SavedAs<LookupTable2D>(
          {"y = f(u0, u1), bilinear on the grid breakpoints0 x breakpoints1",
           {Spec::Required("breakpoints0", "grid along u0 (the table's rows), strictly increasing, >= 2"),
            Spec::Required("breakpoints1", "grid along u1 (the table's columns), strictly increasing, >= 2"),
            Spec::RequiredMatrix("table", "f on the grid: rows = breakpoints0, columns = breakpoints1"),
            OutOfRangeSpec(), Spec::ZeroCrossings("at the breakpoints, where the slope jumps")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<LookupTable2D>(a.vector("breakpoints0"), a.vector("breakpoints1"),
                                                    a.matrix("table"), a.name(), Options(a));
           },
           {{"breakpoints0", {0, 1}}, {"breakpoints1", {0, 1}}, {"table", {2, 2, 0, 1, 1, 2}}}},
          Save2D));
}

}  // namespace blockwork::internal
