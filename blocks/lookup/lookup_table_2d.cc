#include <blockwork/blocks/lookup/lookup_table_2d.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork {

LookupTable2D::LookupTable2D(const Vector& breakpoints0, const Vector& breakpoints1, const Matrix& table,
                             std::string name, LookupTableOptions options)
    : LeafSystem(std::move(name)), breakpoints0_(breakpoints0), breakpoints1_(breakpoints1), table_(table),
      out_of_range_(options.out_of_range), zero_crossings_(options.zero_crossings) {
  const std::string kind = "LookupTable2D";
  internal::CheckBreakpoints(kind, this->name(), "breakpoints0", breakpoints0_);
  internal::CheckBreakpoints(kind, this->name(), "breakpoints1", breakpoints1_);
  if (table_.rows() != breakpoints0_.size() || table_.cols() != breakpoints1_.size()) {
    block_checks::Throw(kind, this->name(), "table",
                        "of shape " + std::to_string(table_.rows()) + "x" + std::to_string(table_.cols()),
                        "shape " + std::to_string(breakpoints0_.size()) + "x" + std::to_string(breakpoints1_.size()) +
                            " (rows: breakpoints0, columns: breakpoints1)");
  }
  for (Eigen::Index j = 0; j < table_.cols(); ++j) {
    for (Eigen::Index i = 0; i < table_.rows(); ++i) {
      if (!std::isfinite(table_(i, j))) {
        block_checks::Throw(kind, this->name(), "table",
                            "a matrix with table(" + std::to_string(i) + ", " + std::to_string(j) +
                                ") = " + block_checks::FormatDouble(table_(i, j)),
                            "every entry finite");
      }
    }
  }

  u0_ = DeclareInputPort("u0", 1);
  u1_ = DeclareInputPort("u1", 1);
  y_ = DeclareVectorOutputPort("y", 1, Feedthrough::On({u0_, u1_}), &LookupTable2D::CalcY);
  if (!zero_crossings_) return;
  const bool clamp = out_of_range_ == LookupOutOfRange::kClamp;
  // The grid lines where the slope can jump: all with kClamp, the interior ones with kExtrapolate.
  auto declare = [&](InputPortIndex u, const std::string& input, const Vector& b) {
    const Eigen::Index first = clamp ? 0 : 1, last = clamp ? b.size() - 1 : b.size() - 2;
    for (Eigen::Index j = first; j <= last; ++j)
      DeclareInputLevelWitness(input + "_breakpoint" + std::to_string(j), u, 0, b[j]);
  };
  declare(u0_, "u0", breakpoints0_);
  declare(u1_, "u1", breakpoints1_);
}

void LookupTable2D::CalcY(const Context& context, VectorRef y) const {
  const bool clamp = out_of_range_ == LookupOutOfRange::kClamp;
  const internal::LookupSegment r = internal::FindLookupSegment(breakpoints0_, context.input(u0_)(0), clamp);
  const internal::LookupSegment c = internal::FindLookupSegment(breakpoints1_, context.input(u1_)(0), clamp);
  const Eigen::Index i = r.j, j = c.j;
  const double s = r.t, t = c.t;
  y[0] = (1.0 - s) * ((1.0 - t) * table_(i, j) + t * table_(i, j + 1)) +
         s * ((1.0 - t) * table_(i + 1, j) + t * table_(i + 1, j + 1));
}

}  // namespace blockwork
