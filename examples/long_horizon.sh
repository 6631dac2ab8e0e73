#!/usr/bin/env bash
# Long-horizon run of the paper's loop: the motion and the force
# profile repeated back to back for 200 s (20 periods of T_f). Checks that
# the run completes and that the adaptive estimates stay bounded, comparing
# the first and the last period. Not part of CI (about 10 s of wall time).
#   examples/long_horizon.sh [OUT_DIR] [T_FINAL]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/long_horizon}
t_final=${2:-200}
repeats=$(( (${t_final%.*} + 9) / 10 ))
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target paper_reproduction
build/examples/paper_reproduction --out "$out" --t-final "$t_final" --force-repeats "$repeats" --no-figures

grep -q '"completed": true' "$out/metrics.json" || { echo "long_horizon: the run did not complete" >&2; exit 1; }
# Per-period extremes of the adaptive estimates and of the errors.
awk -F, -v T=10 '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  {
    t = $col["t"]; k = t > 0 ? int((t - 1e-9) / T) : 0; if (k > last) last = k   # period k covers (kT, (k+1)T]
    for (j = 1; j <= 5; ++j) {
      v = $col["p_hat" j]
      if (!((k, j) in pmin)) { pmin[k, j] = v; pmax[k, j] = v }
      if (v > pmax[k, j]) pmax[k, j] = v
      if (v < pmin[k, j]) pmin[k, j] = v
    }
    m = $col["mu_hat"]; if (!(k in mumax) || m > mumax[k]) mumax[k] = m; if (!(k in mumin) || m < mumin[k]) mumin[k] = m
    ex = $col["x"] - $col["x_d"]; if (ex < 0) ex = -ex; if (ex > xerr[k]) xerr[k] = ex
    ef = $col["f_n"] - $col["F_d"]; if (ef < 0) ef = -ef; if (t - k * T > 1 && ef > ferr[k]) ferr[k] = ef
  }
  END {
    printf "| period | p_hat1 | p_hat2 | p_hat3 | p_hat4 | p_hat5 | mu_hat range | max x err [mm] | max force err, t>1 s into the period [N] |\n"
    printf "|---|---|---|---|---|---|---|---|---|\n"
    for (k = 0; k <= last; ++k) {
      if (k > 1 && k < last - 1 && k % 5 != 0) continue
      printf "| %d | ", k
      for (j = 1; j <= 5; ++j) printf "%.4f–%.4f | ", pmin[k, j], pmax[k, j]
      printf "%.4f–%.4f | %.3f | %.4f |\n", mumin[k], mumax[k], 1000 * xerr[k], ferr[k]
    }
  }' "$out/trace.csv" | tee "$out/long_horizon.md"
