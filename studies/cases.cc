// The cases of a study: see cases.h.
#include <blockwork/studies/cases.h>

#include <blockwork/framework/splitmix.h>
#include <blockwork/io/numbers.h>

#include <boost/math/special_functions/erf.hpp>

#include <cmath>
#include <numeric>

namespace blockwork::studies {

namespace {

// SplitMix64 (framework/splitmix.h) turns counters into independent-looking uniforms.
constexpr auto Mix = SplitMix64;

// The Latin hypercube's permutations use their own stream, apart from the cases'.
constexpr std::uint64_t kPermutationStream = 0x4c48532d7065726dULL;  // "LHS-perm"

std::string Vector(const std::vector<double>& x) {
  if (x.size() == 1) return io::FormatNumber(x[0]);
  std::string out = "[";
  for (std::size_t i = 0; i < x.size(); ++i) out += (i ? ", " : "") + io::FormatNumber(x[i]);
  return out + "]";
}

// The value of a random axis at the uniform number u in (0, 1).
double Quantile(const ParameterAxis& a, double u) {
  switch (a.kind) {
    case ParameterAxis::Kind::kUniform: return a.a + u * (a.b - a.a);
    case ParameterAxis::Kind::kLogUniform: return std::exp(std::log(a.a) + u * (std::log(a.b) - std::log(a.a)));
    case ParameterAxis::Kind::kNormal: return a.a + a.b * std::sqrt(2.0) * boost::math::erf_inv(2.0 * u - 1.0);
    default: return 0.0;
  }
}

}  // namespace

std::uint64_t CaseBits(std::uint64_t seed, long case_id, long dimension) {
  return Mix(Mix(Mix(seed) ^ static_cast<std::uint64_t>(case_id)) ^ static_cast<std::uint64_t>(dimension));
}

double CaseUniform(std::uint64_t seed, long case_id, long dimension) {
  return (static_cast<double>(CaseBits(seed, case_id, dimension) >> 11) + 0.5) * 0x1.0p-53;
}

std::vector<StudyCase> GenerateCases(const StudyFile& study) {
  const long total = CaseCount(study);
  const long samples = study.samples;

  // The dimensions of the draws: one per random or seed axis, or one per
  // entry of a per-entry axis, numbered in file order.
  std::vector<long> first_dimension(study.parameters.size(), -1);
  long dimensions = 0;
  for (std::size_t k = 0; k < study.parameters.size(); ++k) {
    const ParameterAxis& a = study.parameters[k];
    if (a.is_grid()) continue;
    first_dimension[k] = dimensions;
    dimensions += a.per_entry ? a.size : 1;
  }
  // A Latin hypercube: for each dimension a permutation of the strata
  // 0..samples-1 (Fisher-Yates), computed once from the study seed.
  std::vector<std::vector<long>> strata;
  if (study.sampling == Sampling::kLatinHypercube) {
    strata.resize(static_cast<std::size_t>(dimensions));
    for (long d = 0; d < dimensions; ++d) {
      std::vector<long>& perm = strata[static_cast<std::size_t>(d)];
      perm.resize(static_cast<std::size_t>(samples));
      std::iota(perm.begin(), perm.end(), 0L);
      for (long i = samples - 1; i > 0; --i) {
        const std::uint64_t r = CaseBits(study.seed ^ kPermutationStream, d, i);
        std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(r % static_cast<std::uint64_t>(i + 1))]);
      }
    }
  }
  auto uniform = [&](long id, long d) {
    const double u = CaseUniform(study.seed, id, d);
    if (strata.empty()) return u;
    const long sample = id % samples;
    return (static_cast<double>(strata[static_cast<std::size_t>(d)][static_cast<std::size_t>(sample)]) + u) /
           static_cast<double>(samples);
  };

  std::vector<StudyCase> cases(static_cast<std::size_t>(total));
  for (long id = 0; id < total; ++id) {
    StudyCase& c = cases[static_cast<std::size_t>(id)];
    c.id = id;
    long grid = id / samples;  // the grid index, decoded with the first axis outermost
    std::vector<std::size_t> grid_index(study.parameters.size(), 0);
    for (std::size_t k = study.parameters.size(); k-- > 0;) {
      const ParameterAxis& a = study.parameters[k];
      if (!a.is_grid()) continue;
      const long n = static_cast<long>(a.values.size());
      grid_index[k] = static_cast<std::size_t>(grid % n);
      grid /= n;
    }
    for (std::size_t k = 0; k < study.parameters.size(); ++k) {
      const ParameterAxis& a = study.parameters[k];
      const long d = first_dimension[k];
      if (a.kind == ParameterAxis::Kind::kValues) {
        const std::string& v = a.values[grid_index[k]];
        c.cells.push_back(v);
        c.settings.push_back({a.path, v});
      } else if (a.kind == ParameterAxis::Kind::kRange) {
        const std::string& v = a.values[grid_index[k]];
        c.cells.push_back(v);
        c.settings.push_back({a.path, Vector(std::vector<double>(static_cast<std::size_t>(a.size), io::ParseNumber(v, a.path)))});
      } else if (a.kind == ParameterAxis::Kind::kSeed) {
        const std::string v = std::to_string(CaseBits(study.seed, id, d) >> 32);
        c.cells.push_back(v);
        c.settings.push_back({a.path, v});
      } else if (a.per_entry) {
        std::vector<double> x;
        for (int i = 0; i < a.size; ++i) {
          x.push_back(Quantile(a, uniform(id, d + i)));
          c.cells.push_back(io::FormatNumber(x.back()));
        }
        c.settings.push_back({a.path, Vector(x)});
      } else {
        const double x = Quantile(a, uniform(id, d));
        c.cells.push_back(io::FormatNumber(x));
        c.settings.push_back({a.path, Vector(std::vector<double>(static_cast<std::size_t>(a.size), x))});
      }
    }
  }
  return cases;
}

}  // namespace blockwork::studies
