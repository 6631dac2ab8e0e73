// Shared helpers of the benchmark programs: a reporter that, after the
// usual console table, prints every figure as a ratio against the baseline
// measured in the same run, and optionally writes them as a TSV file for
// the plots of docs/performance.md.
//
// Naming convention: a benchmark registered as "<family>/<variant>" with
// arguments; the variant "flat" (or "baseline"; "dense" for linear
// solvers, "bdf" for integration methods) is the baseline of its family. For every other variant with the
// same arguments the summary gives
//   ratio = cpu_time(variant) / cpu_time(baseline)
// and, when the run has a counter "units" (leaves, blocks, states), the
// overhead per unit (cpu_time(variant) - cpu_time(flat)) / units in ns.
// A benchmark that measures its baseline itself, interleaved with the
// variant, reports the counters paired_ns, paired_base_ns and paired_ratio;
// the summary shows those instead.
//
// CPU time, not wall time: the benchmark machine is shared, and CPU time is
// far less disturbed by other processes being scheduled.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace blockwork::bench {

/// The q-quantile (0 <= q <= 1) of `v`, nearest rank (for paired measurements).
inline double Quantile(std::vector<double> v, double q) {
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

inline double ToNanoseconds(double value, benchmark::TimeUnit unit) {
  switch (unit) {
    case benchmark::kSecond: return value * 1e9;
    case benchmark::kMillisecond: return value * 1e6;
    case benchmark::kMicrosecond: return value * 1e3;
    default: return value;
  }
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  struct Entry {
    std::string family, variant, args;
    double cpu_ns{0.0};
    std::map<std::string, double> counters;
  };

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      // With repetitions keep the median; without, the single run.
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (r.error_occurred || (aggregate && r.aggregate_name != "median")) continue;
      if (!aggregate && r.repetitions > 1) continue;
      Entry e;
      const std::string& fn = r.run_name.function_name;
      const auto slash = fn.find('/');
      e.family = fn.substr(0, slash);
      e.variant = slash == std::string::npos ? "" : fn.substr(slash + 1);
      e.args = r.run_name.args;
      e.cpu_ns = ToNanoseconds(r.GetAdjustedCPUTime(), r.time_unit);
      for (const auto& [name, c] : r.counters) e.counters[name] = c.value;
      entries_.push_back(e);
    }
  }

  /// Prints the ratio table; writes it to `tsv_path` as well when not empty.
  void PrintSummary(const std::string& tsv_path) const {
    std::ofstream tsv;
    if (!tsv_path.empty()) {
      tsv.open(tsv_path);
      tsv << "family\tvariant\targs\tcpu_ns\tbaseline_ns\tratio\toverhead_ns_per_unit\tunits\tcounters\n";
    }
    std::printf("\n%-22s %-14s %-12s %14s %14s %8s %14s\n", "family", "variant", "args", "cpu [ns]",
                "base [ns]", "ratio", "extra ns/unit");
    for (const Entry& e : entries_) {
      if (IsBaseline(e.variant)) continue;
      const Entry* base = nullptr;
      for (const char* b : {"flat", "baseline", "dense", "bdf"})
        if (base == nullptr) base = Find(e.family, b, e.args);
      // A size without a baseline run (e.g. a dense solve too slow to run)
      // is still listed, with NaN for the ratio.
      const Entry none{};
      const double nan = std::numeric_limits<double>::quiet_NaN();
      double cpu_ns = e.cpu_ns;
      double base_ns = base ? base->cpu_ns : nan;
      double ratio = cpu_ns / base_ns;
      if (e.counters.count("paired_ratio") != 0) {  // measured against its own interleaved baseline
        cpu_ns = e.counters.at("paired_ns");
        base_ns = e.counters.at("paired_base_ns");
        ratio = e.counters.at("paired_ratio");
      }
      const auto u = e.counters.find("units");
      const double units = u == e.counters.end() ? 0.0 : u->second;
      const double per_unit = units > 0 ? (cpu_ns - base_ns) / units : 0.0;
      std::printf("%-22s %-14s %-12s %14.1f %14.1f %8.3f %14.2f\n", e.family.c_str(), e.variant.c_str(),
                  e.args.c_str(), cpu_ns, base_ns, ratio, per_unit);
      if (tsv.is_open())
        tsv << e.family << '\t' << e.variant << '\t' << e.args << '\t' << cpu_ns << '\t' << base_ns << '\t'
            << ratio << '\t' << per_unit << '\t' << units << '\t' << Counters(e) << ';' << Counters(base ? *base : none, "base_")
            << '\n';
    }
  }

  const std::vector<Entry>& entries() const { return entries_; }
  static std::string Counters(const Entry& e, const std::string& prefix = "") {
    std::string out;
    for (const auto& [name, value] : e.counters)
      out += (out.empty() ? "" : ";") + prefix + name + "=" + std::to_string(value);
    return out;
  }
  static bool IsBaseline(const std::string& v) { return v == "flat" || v == "baseline" || v == "dense" || v == "bdf"; }

 private:
  const Entry* Find(const std::string& family, const std::string& variant, const std::string& args) const {
    for (const Entry& e : entries_)
      if (e.family == family && e.variant == variant && e.args == args) return &e;
    return nullptr;
  }
  std::vector<Entry> entries_;
};

/// main() of every benchmark program: the usual Google Benchmark flags plus
/// --summary_tsv=<path> for the ratio table.
inline int RunWithSummary(int argc, char** argv) {
  std::string tsv;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--summary_tsv=", 14) == 0)
      tsv = argv[i] + 14;
    else
      args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintSummary(tsv);
  benchmark::Shutdown();
  return 0;
}

}  // namespace blockwork::bench

#define BLOCKWORK_BENCHMARK_MAIN() \
  int main(int argc, char** argv) { return blockwork::bench::RunWithSummary(argc, argv); }
