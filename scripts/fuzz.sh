#!/usr/bin/env bash
# Builds the diagram-file fuzz target (tests/fuzz/diagram_file_fuzz.cc:
# libFuzzer with clang-14, under ASan + UBSan) in build-fuzz/ and runs it on
# one core for a bounded time, from the corpus in the repository (and the
# paper's diagram files, diagrams/paper/) with its dictionary
# (docs/hardening.md, "Fuzzing the diagram-file loader"). Any finding (an exception other
# than blockwork::Error, a crash, a sanitizer report, a leak, an input taking
# more than 5 s or 2 GiB) fails the run and leaves the input in
# build-fuzz/artifacts/. scripts/test.sh runs it for 30 s.
#   scripts/fuzz.sh [SECONDS] [more libFuzzer flags]    (default 30 s)
# New inputs the run finds go to build-fuzz/corpus/ (kept between runs, not
# in git); the inputs of a finding belong in tests/fuzz/corpus/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift $(($# > 0 ? 1 : 0))
root=$(pwd)

# Only the libraries the loader needs, instrumented; no tests, examples or benchmarks.
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DBLOCKWORK_FUZZ=ON
cmake --build build-fuzz -j2 --target diagram_file_fuzz

# Includes and bases resolve in the current folder: a fresh one holding only
# the files inputs may include (the target skips inputs naming other paths):
# the fixtures, and the paper's nominal file its variants are based on.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp tests/fuzz/files/*.yaml "$work/"
paper=()
if compgen -G "diagrams/paper/*.yaml" > /dev/null; then
  cp diagrams/paper/*.yaml "$work/"
  paper=("$root/diagrams/paper")
fi
mkdir -p build-fuzz/corpus build-fuzz/artifacts
export ASAN_OPTIONS=detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$work" && "$root/build-fuzz/tests/fuzz/diagram_file_fuzz" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
   -dict="$root/tests/fuzz/yaml.dict" -artifact_prefix="$root/build-fuzz/artifacts/" -print_final_stats=1 "$@" \
   "$root/build-fuzz/corpus" "$root/tests/fuzz/corpus" "${paper[@]}")
