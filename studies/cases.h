// The cases of a study: the grid (the product of the grid axes, the first
// axis outermost) times `samples` draws of the random and seed axes.
//
//   for (const StudyCase& c : GenerateCases(study))
//     io::SetParameter(file_copy, c.settings[k], registry);
//
// Case id = grid index * samples + sample index, so the ids and everything
// drawn for them are fixed by the study file alone: a case's draws and
// noise seeds come from (study seed, case id, dimension) through a
// counter-based generator (CaseUniform), never from a generator shared
// between cases, and a Latin hypercube's permutations are computed once
// from the study seed. Any number of threads or ranks, in any order, gives
// every case the same values.
#pragma once

#include <blockwork/studies/study_file.h>

#include <cstdint>
#include <string>
#include <vector>

namespace blockwork::studies {

/// One case: its id and the value of every parameter.
struct StudyCase {
  long id{0};  ///< 0, 1, ..., CaseCount(study) - 1
  /// results.csv's parameter cells, one per column of the axes in order
  /// (ParameterAxis::columns): YAML text of a listed value, a number in
  /// its shortest exact form (io::FormatNumber), or a seed.
  std::vector<std::string> cells;
  /// What the case sets, one per axis, for io::SetParameter.
  std::vector<io::ParameterSetting> settings;
};

/// Every case of `study`, in id order.
std::vector<StudyCase> GenerateCases(const StudyFile& study);

/// A number uniform on (0, 1) for (seed, case id, dimension): SplitMix64
/// of the three, 53 bits, never 0 or 1. The same on every machine.
double CaseUniform(std::uint64_t seed, long case_id, long dimension);

/// A 64-bit hash of (seed, case id, dimension) (the bits CaseUniform uses).
std::uint64_t CaseBits(std::uint64_t seed, long case_id, long dimension);

}  // namespace blockwork::studies
