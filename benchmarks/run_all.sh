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
PROGRAMS="framework_overhead scale vanderpol closed_loop diagram_file"
# All of them, or the figure (which reads three) would be drawn from
# missing data over the committed one.
for p in $PROGRAMS; do
  if [ ! -x "$BUILD/benchmarks/bench_$p" ]; then
    echo "run_all.sh: $BUILD/benchmarks/bench_$p is not built; build all of them first:" >&2
    echo "  cmake --build $BUILD -j2 --target$(printf ' bench_%s' $PROGRAMS)" >&2
    exit 1
  fi
done
for p in $PROGRAMS; do
  echo "== bench_$p"
  # No pipe into tee: sh has no pipefail, and a failed program must stop the script.
  "$BUILD/benchmarks/bench_$p" --benchmark_counters_tabular=true --summary_tsv="$OUT/$p.tsv" > "$OUT/$p.txt"
  cat "$OUT/$p.txt"
done
# Stiff chain: N, solver, cpu ns, steps (from the counters column).
awk -F'\t' '$1 == "StiffChain" {
  match($9, /;base_steps=[0-9.]+/); bs = substr($9, RSTART + 12, RLENGTH - 12);
  match($9, /^steps=[0-9.]+|;steps=[0-9.]+/); s = substr($9, RSTART, RLENGTH); sub(/.*=/, "", s);
  print $3, $2, $4, s, $5, bs }' "$OUT/scale.tsv" > "$OUT/stiff.dat"
gnuplot -e "dir='$OUT'; out='$ROOT/docs/figures/perf_scaling.png'" "$HERE/plot_scaling.gp"
echo "figure: $ROOT/docs/figures/perf_scaling.png"
