#!/bin/sh
# Runs every benchmark program (a few minutes in all), keeps their console
# tables and ratio summaries (TSV) in OUT, and draws the scaling figure.
#   benchmarks/run_all.sh [BUILD_DIR] [OUT_DIR]
# BUILD_DIR defaults to build-bench (configured with -DCMAKE_BUILD_TYPE=Release).
set -e
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$HERE")
BUILD=${1:-$ROOT/build-bench}
OUT=${2:-$BUILD/perf}
mkdir -p "$OUT"
for p in framework_overhead scale vanderpol closed_loop; do
  if [ -x "$BUILD/benchmarks/bench_$p" ]; then
    echo "== bench_$p"
    "$BUILD/benchmarks/bench_$p" --benchmark_counters_tabular=true --summary_tsv="$OUT/$p.tsv" | tee "$OUT/$p.txt"
  fi
done
# Stiff chain: N, solver, cpu ns, steps (from the counters column).
awk -F'\t' '$1 == "StiffChain" {
  match($9, /;base_steps=[0-9.]+/); bs = substr($9, RSTART + 12, RLENGTH - 12);
  match($9, /^steps=[0-9.]+|;steps=[0-9.]+/); s = substr($9, RSTART, RLENGTH); sub(/.*=/, "", s);
  print $3, $2, $4, s, $5, bs }' "$OUT/scale.tsv" > "$OUT/stiff.dat"
gnuplot -e "dir='$OUT'; out='$ROOT/docs/figures/perf_scaling.png'" "$HERE/plot_scaling.gp"
echo "figure: $ROOT/docs/figures/perf_scaling.png"
