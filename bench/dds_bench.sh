#!/usr/bin/env bash
# End-to-end DDS benchmarks, both vendors, in a private network namespace, RUNS times (default 3): the
# agreement with 10, 30 and 50 pursuer processes (median latency, rounds and deliveries per epoch), the
# lockstep ticks/s of the paper scenario and the RSS of each agent process, and in every run the round trip
# of `ddsperf ping`/`pong` as the transport's own reference. Every figure is also given as a ratio to that
# run's ddsperf median round trip; the tables give the median over runs of each run's median.
# usage: bench/dds_bench.sh [EPISODES]    (run as root after ./run.sh build)
#   RUNS=3  PROFILE=localhost|loopback-multicast (config/<vendor>/<PROFILE>.xml)  SIZES="10 30 50"
#   VENDORS="fastdds cyclonedds"
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-8}"
runs="${RUNS:-3}"
profile="${PROFILE:-localhost}"
sizes="${SIZES:-10 30 50}"
vendors="${VENDORS:-fastdds cyclonedds}"
work="$(mktemp -d /tmp/pursuit-bench.XXXXXX)"
ns="pursuit-bench-$$"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
if [ "$profile" = loopback-multicast ]; then
  ip netns exec "$ns" ip link set lo multicast on
  ip netns exec "$ns" ip route add 224.0.0.0/4 dev lo
fi
in_ns() {
  ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/$profile.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/$profile.xml" "$@"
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

rss_watch() {  # RSS (kB) of the agent processes, twice a second, while a launch runs
  local out=$1
  while sleep 0.5; do
    pgrep -f "pursuit.* agent " | while read -r pid; do awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null; done >> "$out"
  done
}

lost_agents() { python3 "$root/bench/lost_agents.py" "$1"; }  # RESULTS: empty, or which agents the run lost

launch() {  # vendor scenario out
  in_ns "$root/build/$1/cli/pursuit" --log-level error launch --scenario "$2" --episodes "$episodes" --domain 21 \
    --out "$3" --timeout 600 --world-timeout-ms 120000 > /dev/null 2> "$3.err" ||
    { echo "dds_bench.sh: launch of $2 on $1 failed:" >&2; tail -n 5 "$3.err" >&2; return 1; }
  # A lost agent changes what is measured (fewer processes, reopened agreements, episodes without it).
  local lost; lost="$(lost_agents "$3/results.json")"
  [ -z "$lost" ] || { echo "dds_bench.sh: launch of $2 on $1 lost agents during the run: $lost;" \
    "its figures would not be those of $(basename "$2" .yaml) with every agent, so the benchmark fails:" >&2
    grep '^launch: ' "$3.err" | tail -n 5 >&2; return 1; }
}

rows="$work/rows.jsonl"
for ((run = 1; run <= runs; run++)); do
  in_ns ddsperf -D 5 pong > /dev/null 2>&1 & pong=$!
  in_ns ddsperf -D 5 ping > "$work/ping-$run.txt" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  rtt_us="$(python3 - "$work/ping-$run.txt" <<'PY'
import re, sys
# ddsperf ping prints per-second lines "... mean XXus min XXus 50% XXus ..."; take the median of the 50% column.
vals = [float(m.group(1)) for m in re.finditer(r"50%\s+([0-9.]+)us", open(sys.argv[1]).read())]
vals.sort()
print(vals[len(vals) // 2] if vals else 0)
PY
)"
  for v in $vendors; do
    for n in $sizes; do
      out="$work/$v-$n-$run"
      launch "$v" "$(scenario "$n")" "$out"
      python3 - "$out/results.json" "$v" "$n" "$run" "$rtt_us" >> "$rows" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))
e = r["epochs"][1:]  # the first epoch of a run includes discovery
print(json.dumps({"kind": "agreement", "vendor": sys.argv[2], "n": int(sys.argv[3]), "run": int(sys.argv[4]),
                  "rtt_us": float(sys.argv[5]), "epochs": len(e),
                  "latency_us": statistics.median(x["agreement_us"] for x in e),
                  "max_rounds": max(x["rounds"] for x in r["epochs"]),
                  "rounds": [x["rounds"] for x in r["epochs"]],
                  "deliveries": statistics.median(x.get("deliveries", 0) for x in e)}))
PY
    done
    out="$work/$v-paper-$run"
    rss="$out.rss"; : > "$rss"
    rss_watch "$rss" & watcher=$!
    launch "$v" "$root/scenarios/paper.yaml" "$out"
    kill "$watcher" 2>/dev/null || true
    wait "$watcher" 2>/dev/null || true
    python3 - "$out/results.json" "$v" "$run" "$rtt_us" "$rss" >> "$rows" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))
rates = [e["ticks"] / (e["wall_us"] / 1e6) for e in r["episodes"] if e["wall_us"] > 0]
rss = [int(x) for x in open(sys.argv[5]).read().split()] or [0]
print(json.dumps({"kind": "lockstep", "vendor": sys.argv[2], "run": int(sys.argv[3]), "rtt_us": float(sys.argv[4]),
                  "ticks_per_s": statistics.median(rates), "rss_median_kb": statistics.median(rss),
                  "rss_max_kb": max(rss)}))
PY
  done
done

python3 - "$rows" "$profile" "$episodes" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
med = statistics.median
rtts = sorted({(r["run"], r["rtt_us"]) for r in rows})
print(f"profile {sys.argv[2]}, {sys.argv[3]} episodes per launch, runs: {len(rtts)}; "
      f"ddsperf median round trip per run: {', '.join(f'{t:.1f} µs' for _, t in rtts)}")
print()
print("| vendor | pursuers | agreement median (median of runs) | in round trips | per run (RTTs) | max rounds | "
      "deliveries per epoch (median) | bound 2·N·(N−1) |")
print("|---|---|---|---|---|---|---|---|")
for v in ("fastdds", "cyclonedds"):
    for n in sorted({r["n"] for r in rows if r["kind"] == "agreement"}):
        rs = [r for r in rows if r["kind"] == "agreement" and r["vendor"] == v and r["n"] == n]
        if not rs: continue
        ratios = [r["latency_us"] / r["rtt_us"] for r in rs if r["rtt_us"] > 0]
        print(f"| {v} | {n} | {med(r['latency_us'] for r in rs) / 1000:.2f} ms | {med(ratios):.0f} | "
              f"{', '.join(f'{x:.0f}' for x in ratios)} | {max(r['max_rounds'] for r in rs)} | "
              f"{med(r['deliveries'] for r in rs):.0f} | {2 * n * (n - 1)} |")
print()
print("| vendor | lockstep ticks/s (median of runs) | one tick in round trips | agent RSS median | max |")
print("|---|---|---|---|---|")
for v in ("fastdds", "cyclonedds"):
    rs = [r for r in rows if r["kind"] == "lockstep" and r["vendor"] == v]
    if not rs: continue
    tick_rtts = [1e6 / r["ticks_per_s"] / r["rtt_us"] for r in rs if r["rtt_us"] > 0]
    print(f"| {v} | {med(r['ticks_per_s'] for r in rs):.0f} | {med(tick_rtts):.0f} | "
          f"{med(r['rss_median_kb'] for r in rs) / 1024:.1f} MiB | {max(r['rss_max_kb'] for r in rs) / 1024:.1f} MiB |")
PY
