#!/usr/bin/env bash
# Builds blockwork and runs the main job: the paper's closed loop (10 s),
# writing the trace, figures, metrics and diagram views to results/paper/.
# Extra arguments go to the example (see: build/examples/paper_reproduction --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target paper_reproduction
build/examples/paper_reproduction --out results/paper "$@"
