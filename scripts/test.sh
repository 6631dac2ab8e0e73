#!/usr/bin/env bash
# Builds and runs every test: a Release build, then the same suite under
# AddressSanitizer + UndefinedBehaviorSanitizer in a separate build folder,
# then the framework's and the studies' tests under ThreadSanitizer, then 30 s of fuzzing
# of the diagram-file loader (scripts/fuzz.sh).
#   scripts/test.sh          everything (what CI runs)
#   scripts/test.sh --fast   Release build only, for everyday work
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=2
fast=0
[ "${1:-}" = "--fast" ] && fast=1

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBLOCKWORK_REQUIRE_KLU=ON -DBLOCKWORK_REQUIRE_DOXYGEN=ON \
      -DBLOCKWORK_REQUIRE_OPTIMIZED_SUNDIALS=ON
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")

if [ "$fast" -eq 0 ]; then
  # Sanitized build: tests only (no benchmarks/examples); any report fails
  # the run. -O1 -g1: half the compile time of RelWithDebInfo's -O2 -g (UBSan's
  # checks are costly to optimize), the same test time, and stack traces with
  # file and line.
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
        -DBLOCKWORK_SANITIZE=ON -DBLOCKWORK_REQUIRE_KLU=ON -DBLOCKWORK_USE_DEBIAN_SUNDIALS=ON \
        -DBLOCKWORK_BUILD_BENCHMARKS=OFF -DBLOCKWORK_BUILD_EXAMPLES=OFF
  cmake --build build-asan -j"$jobs"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  (cd build-asan && ctest --output-on-failure -j"$jobs" -LE no_sanitizer)

  # ThreadSanitizer: the framework's test programs (the thread rules,
  # docs/hardening.md "Limits and rules") and the studies' (cases on
  # parallel threads share the parsed files and the block registry, read
  # only: docs/studies.md); nothing else needs a threaded build.
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
        -DBLOCKWORK_SANITIZE_THREAD=ON -DBLOCKWORK_REQUIRE_KLU=ON \
        -DBLOCKWORK_BUILD_BENCHMARKS=OFF -DBLOCKWORK_BUILD_EXAMPLES=OFF
  cmake --build build-tsan -j"$jobs" --target framework_tests simulator_tests studies_tests
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
  build-tsan/tests/framework_tests
  build-tsan/tests/simulator_tests
  build-tsan/tests/studies_tests

  # The diagram-file loader under libFuzzer (clang-14, ASan + UBSan, its own
  # build of only the libraries it needs), 30 s from tests/fuzz/corpus/.
  scripts/fuzz.sh 30
fi
