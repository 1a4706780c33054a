#!/usr/bin/env bash
# End-to-end DDS benchmarks, both vendors, in a private network namespace: agreement latency with 10, 30
# and 50 pursuer processes; lockstep ticks/s on the paper scenario; RSS of each agent process; and, in the
# same run, the round trip of `ddsperf ping`/`pong` as the reference. Prints Markdown tables (medians).
# usage: bench/dds_bench.sh [EPISODES]    (run as root; after ./run.sh build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-8}"
work="$(mktemp -d /tmp/pursuit-bench.XXXXXX)"
ns="pursuit-bench-$$"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
in_ns() {
  ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}

# A scenario with N pursuers and two evaders (Ψ = 4), short episodes: every episode begins an epoch.
scenario() {
  local n=$1 f="$work/pursuers$1.yaml"
  {
    echo "name: bench$n"; echo "seed: 3"; echo "grid: {width: 80, height: 80}"; echo "pursuers:"
    for ((i = 0; i < n; i++)); do echo "  - {id: $i, x: $(( (i * 7) % 80 )), y: $(( (i * 13) % 80 ))}"; done
    echo "evaders:"
    echo "  - {id: 1000, x: 40, y: 41, required: 4, policy: \"flee:0.8\"}"
    echo "  - {id: 1001, x: 70, y: 9, required: 4, policy: \"flee:0.8\"}"
    echo "planner: {kind: shortest}"
    echo "episodes: {max_ticks: 30, life: 300}"
  } > "$f"
  echo "$f"
}

median() { sort -n | awk '{a[NR]=$1} END {if (NR==0) print "n/a"; else if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

rss_watch() {  # median and max RSS (kB) of the agent processes while a launch runs
  local out=$1
  while sleep 0.5; do
    pgrep -f "pursuit.* agent " | while read -r pid; do awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null; done >> "$out"
  done
}

echo "| vendor | pursuers | epochs | rounds (median) | agreement latency median | p90 |"
echo "|---|---|---|---|---|---|"
for v in fastdds cyclonedds; do
  exe="$root/build/$v/cli/pursuit"
  for n in 10 30 50; do
    s="$(scenario "$n")"
    in_ns "$exe" --log-level error launch --scenario "$s" --episodes "$episodes" --domain 21 --out "$work/$v-$n" \
      --timeout 600 > /dev/null 2>&1
    # The first epoch of a run includes discovery; the others are the steady state.
    python3 - "$work/$v-$n/results.json" "$v" "$n" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))
e = r["epochs"][1:]
lat = sorted(x["agreement_us"] for x in e)
p90 = lat[int(0.9 * (len(lat) - 1))] if lat else 0
print(f"| {sys.argv[2]} | {sys.argv[3]} | {len(e)} | {statistics.median(x['rounds'] for x in e)} | "
      f"{statistics.median(lat) / 1000:.2f} ms | {p90 / 1000:.2f} ms |")
PY
  done
done

echo
echo "| vendor | episodes | ticks | lockstep ticks/s (median over episodes) | agent RSS median | max |"
echo "|---|---|---|---|---|---|"
for v in fastdds cyclonedds; do
  exe="$root/build/$v/cli/pursuit"
  rss="$work/rss-$v.txt"; : > "$rss"
  rss_watch "$rss" & watcher=$!
  in_ns "$exe" --log-level error launch --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --domain 22 \
    --out "$work/$v-paper" --timeout 600 > /dev/null 2>&1
  kill "$watcher" 2>/dev/null || true
  python3 - "$work/$v-paper/results.json" "$v" "$rss" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))
rates = [e["ticks"] / (e["wall_us"] / 1e6) for e in r["episodes"] if e["wall_us"] > 0]
rss = [int(x) for x in open(sys.argv[3]).read().split()] or [0]
print(f"| {sys.argv[2]} | {len(r['episodes'])} | {sum(e['ticks'] for e in r['episodes'])} | "
      f"{statistics.median(rates):.0f} | {statistics.median(rss) / 1024:.1f} MiB | {max(rss) / 1024:.1f} MiB |")
PY
done

echo
echo "ddsperf (Cyclone DDS) round trip, same namespace, 5 s:"
in_ns ddsperf -D 5 pong > /dev/null 2>&1 & pong=$!
in_ns ddsperf -D 5 ping 2>&1 | tail -n 3
kill "$pong" 2>/dev/null || true
