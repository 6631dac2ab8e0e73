// The paper loop linearized about a point of the nominal run
// (docs/results.md, "Linearized about the contact phase").
//
// The nominal loop is simulated to `time` and linearized there (no inputs,
// no outputs: the closed loop's A). A variant is linearized at the same
// operating point: its states are copied from the nominal's by name (block
// path and state name), and the states the nominal lacks are set to their
// steady values for their inputs (a DerivativeFilter at rest on its input,
// z1 = u, z2 = 0, as its initialization event starts it); any other missing
// state is an error naming it.
#pragma once

#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/framework/analysis/linearize.h>

#include <string>
#include <vector>

namespace blockwork::diagrams {

/// One loop's linearization at the operating point.
struct LoopLinearization {
  std::string variant;               ///< the variant's registry name
  Linearization linearization;       ///< A (closed loop; no inputs or outputs)
  Eigen::VectorXcd eigenvalues;      ///< of A, by decreasing real part
  Eigen::MatrixXcd eigenvectors;     ///< column k belongs to eigenvalues[k]
  std::vector<std::string> set_steady;  ///< states the nominal lacks, set to their steady values
};

/// The nominal loop linearized at `time` of its run, and each of `variants`
/// at the same operating point (see the file comment). Throws
/// blockwork::Error if the nominal run stops before `time`, for an unknown
/// variant, or a variant state with no steady-value rule.
std::vector<LoopLinearization> LinearizePaperLoop(double time, const std::vector<std::string>& variants,
                                                  ClosedLoopOptions options = ClosedLoopOptions::Defaults());

/// The states whose entries of eigenvector `k` are largest in magnitude
/// (normalized to the largest, at least `threshold`), as "name (0.83)".
std::vector<std::string> DominantStates(const LoopLinearization& loop, int k, double threshold = 0.1);

}  // namespace blockwork::diagrams
