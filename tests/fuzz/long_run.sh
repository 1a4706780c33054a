#!/usr/bin/env bash
# The long fuzz run of docs/reliability.md ("Fuzzing"): each libFuzzer target for RUNS executions (10^6 by
# default), from its seed corpus and its regressions, one target after the other. Not part of
# `./run.sh test`. Prints one line per target: executions, seconds, result; a crash leaves its input in
# BUILD/tests/fuzz/long_run/<target>/ (turn it into a regression: tests/fuzz/regressions/<target>/).
#
# usage: tests/fuzz/long_run.sh [--build DIR] [--runs N] [TARGET...]   (targets: scenario solve wire)
#   DIR: a tree configured with -DPURSUIT_FUZZ=ON (./run.sh test makes build/fuzz); built here if needed.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build/fuzz" runs=1000000 targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scenario solve wire)
[ -f "$build/CMakeCache.txt" ] || { echo "long_run.sh: $build is not configured (./run.sh test makes build/fuzz)" >&2; exit 2; }
cmake --build "$build" -j 2 --target "${targets[@]/#/fuzz_}" >/dev/null

status=0
for t in "${targets[@]}"; do
  work="$build/tests/fuzz/long_run/$t"
  rm -rf "$work" && mkdir -p "$work/corpus"
  inputs=("$work/corpus" "$here/corpus/$t")
  [ -d "$here/regressions/$t" ] && inputs+=("$here/regressions/$t")
  start=$(date +%s)
  result=clean
  "$build/tests/fuzz/fuzz_$t" -runs="$runs" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$work/" "${inputs[@]}" > "$work/log.txt" 2>&1 || { result="FAILED (exit $?)"; status=1; }
  seconds=$(( $(date +%s) - start ))
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -n 1)
  if [ -z "$executed" ]; then executed="$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$work/log.txt" | tail -n 1)"; fi
  units=$(find "$work/corpus" -type f | wc -l)
  printf '%-9s %10s executions %6s s  corpus +%s  %s\n' "$t" "${executed:-?}" "$seconds" "$units" "$result"
  [ "$result" = clean ] || tail -n 40 "$work/log.txt" >&2
done
exit $status
