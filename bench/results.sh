#!/usr/bin/env bash
# Regenerates docs/results.md: the paper's pairing per seed and over seeds 7-11, the ablation coalition x
# planner x fixed/random start, the learning curves and the random-spawn study of the weights eta, all
# from `pursuit sim` runs (bench/results.py says which). A few minutes on 2 cores.
# usage: bench/results.sh [OUT_DIR]   (after ./run.sh build; runs are kept in OUT_DIR, default out/results)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="$root/build/fastdds/cli/pursuit"
[ -x "$exe" ] || { echo "results.sh: $exe is missing: run ./run.sh build first" >&2; exit 2; }
out="${1:-$root/out/results}"
rm -rf "$out"
python3 "$root/bench/results.py" "$exe" "$root/scenarios/paper.yaml" "$out" "$root/docs/results.md"
echo "results.sh: wrote $root/docs/results.md (runs in $out)"
