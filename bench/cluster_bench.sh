#!/usr/bin/env bash
# Multi-host DDS benchmarks on a cluster of network namespaces (scripts/netns-cluster.sh), both vendors:
# the paper run (lockstep ticks/s, median over episodes) and the 10-pursuer agreement (median latency
# over the epochs after the first), each on the cluster (world on host 1, agents on hosts 2 and 3) and,
# in the same run, with every process on host 1 — same flags, same binaries — so that the cluster's
# cost is a ratio; multicast and unicast (--peers, multicast dropped); then, unless LOSS=0, the wall time
# of one 150-tick episode of the paper scenario under random loss (0, 10 and 30 %, on host 2 and on all
# hosts), as the multi-host tests run it. Prints Markdown tables.
# usage: [LOSS=0|1] [RATIOS=0|1] bench/cluster_bench.sh [EPISODES] [REPEATS]   (root; after ./run.sh build)
#   RATIOS=0 skips the first table, LOSS=0 the second.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-6}" repeats="${2:-3}"
cluster_sh="$root/scripts/netns-cluster.sh"
name="cb$$"
work="$(mktemp -d /tmp/pursuit-cluster-bench.XXXXXX)"
trap '"$cluster_sh" down "$name" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
"$cluster_sh" up "$name" 3 > /dev/null
a1="$("$cluster_sh" addr "$name" 1)" a2="$("$cluster_sh" addr "$name" 2)" a3="$("$cluster_sh" addr "$name" 3)"
on() { local h=$1; shift; "$cluster_sh" exec "$name" "$h" "$@"; }

# Ten pursuers, two evaders (Ψ = 4), 30-tick episodes: every episode begins an epoch (as bench/dds_bench.sh).
agreement="$work/agreement10.yaml"
{
  echo "name: bench10"; echo "seed: 3"; echo "grid: {width: 80, height: 80}"; echo "pursuers:"
  for ((i = 0; i < 10; i++)); do echo "  - {id: $i, x: $(( (i * 7) % 80 )), y: $(( (i * 13) % 80 ))}"; done
  echo "evaders:"
  echo "  - {id: 1000, x: 40, y: 41, required: 4, policy: \"flee:0.8\"}"
  echo "  - {id: 1001, x: 70, y: 9, required: 4, policy: \"flee:0.8\"}"
  echo "planner: {kind: shortest}"
  echo "episodes: {max_ticks: 30, life: 300}"
} > "$agreement"

# run VENDOR SCENARIO LAYOUT OUT NET...: the world and one process per agent; LAYOUT one|spread.
run() {
  local exe="$root/build/$1/cli/pursuit" scenario=$2 layout=$3 out=$4; shift 4
  local ids pids=() h i=0
  ids="$(python3 -c "import yaml,sys; s=yaml.safe_load(open(sys.argv[1])); print(' '.join(f\"pursuer:{p['id']}\" for p in s['pursuers']) + ' ' + ' '.join(f\"evader:{e['id']}\" for e in s['evaders']))" "$scenario")"
  on 1 "$exe" --log-level error world --scenario "$scenario" --episodes "$episodes" --out "$out" "$@" > /dev/null 2>&1 &
  local world=$!
  for spec in $ids; do
    h=1; [ "$layout" = spread ] && h=$((2 + i % 2)); i=$((i + 1))
    on "$h" "$exe" --log-level error agent --role "${spec%%:*}" --id "${spec##*:}" --scenario "$scenario" "$@" \
      > /dev/null 2>&1 &
    pids+=($!)
  done
  timeout 600 tail --pid="$world" -f /dev/null || true
  local pid
  for pid in "${pids[@]}"; do timeout 30 tail --pid="$pid" -f /dev/null || kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
ticks() { python3 -c "import json,statistics,sys; r=json.load(open(sys.argv[1])); print(statistics.median(e['ticks']/(e['wall_us']/1e6) for e in r['episodes'] if e['wall_us']>0))" "$1/results.json"; }
agree() { python3 -c "import json,statistics,sys; r=json.load(open(sys.argv[1])); print(statistics.median(x['agreement_us'] for x in r['epochs'][1:])/1000)" "$1/results.json"; }
wall() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(sum(e['wall_us'] for e in r['episodes'])/1e6)" "$1/results.json"; }
median() { sort -n | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

[ "${RATIOS:-1}" = 0 ] || echo "| vendor | discovery | paper ticks/s one host | cluster | ratio | agreement 10 one host | cluster | ratio |"
[ "${RATIOS:-1}" = 0 ] || echo "|---|---|---|---|---|---|---|---|"
for v in fastdds cyclonedds; do
  [ "${RATIOS:-1}" = 0 ] && break
  for mode in multicast unicast; do
    net=(--interface eth0)
    if [ "$mode" = unicast ]; then
      "$cluster_sh" drop-multicast "$name" all
      net=(--peers "$a1,$a2,$a3")
    fi
    for ((k = 0; k < repeats; k++)); do  # one host and cluster back to back, repeated: medians of each
      for layout in one spread; do
        run "$v" "$root/scenarios/paper.yaml" "$layout" "$work/p-$v-$mode-$layout-$k" "${net[@]}"
        ticks "$work/p-$v-$mode-$layout-$k" >> "$work/ticks-$v-$mode-$layout"
        run "$v" "$agreement" "$layout" "$work/a-$v-$mode-$layout-$k" "${net[@]}"
        agree "$work/a-$v-$mode-$layout-$k" >> "$work/agree-$v-$mode-$layout"
      done
    done
    [ "$mode" = unicast ] && "$cluster_sh" allow-multicast "$name" all
    t1=$(median < "$work/ticks-$v-$mode-one") t2=$(median < "$work/ticks-$v-$mode-spread")
    g1=$(median < "$work/agree-$v-$mode-one") g2=$(median < "$work/agree-$v-$mode-spread")
    python3 -c "import sys; v,m,t1,t2,g1,g2=sys.argv[1:]; t1,t2,g1,g2=map(float,(t1,t2,g1,g2)); print(f'| {v} | {m} | {t1:.0f} | {t2:.0f} | {t2/t1:.2f} | {g1:.2f} ms | {g2:.2f} ms | {g2/g1:.2f} |')" \
      "$v" "$mode" "$t1" "$t2" "$g1" "$g2"
  done
done

[ "${LOSS:-1}" = 0 ] && exit 0
short="$work/paper150.yaml"
sed 's/max_ticks: 1000/max_ticks: 150/' "$root/scenarios/paper.yaml" > "$short"
episodes=1
echo
echo "| vendor | loss | where | wall time, one 150-tick episode (median of $repeats) | ratio to no loss |"
echo "|---|---|---|---|---|"
for v in fastdds cyclonedds; do
  base=""
  for spec in 0:all 10:2 30:2 10:all 30:all; do
    p=${spec%%:*} where=${spec##*:}
    "$cluster_sh" loss "$name" all 0
    [ "$p" -gt 0 ] && "$cluster_sh" loss "$name" "$where" "$p"
    : > "$work/wall-$v-$p-$where"
    for ((k = 0; k < repeats; k++)); do
      run "$v" "$short" spread "$work/l-$v-$p-$where-$k" --interface eth0
      wall "$work/l-$v-$p-$where-$k" >> "$work/wall-$v-$p-$where"
    done
    w=$(median < "$work/wall-$v-$p-$where")
    [ -z "$base" ] && base=$w
    label="host 2"; [ "$where" = all ] && label="all hosts"; [ "$p" -eq 0 ] && label="—"
    python3 -c "import sys; print(f'| {sys.argv[1]} | {sys.argv[2]} % | {sys.argv[3]} | {float(sys.argv[4]):.2f} s | {float(sys.argv[4])/float(sys.argv[5]):.2f} |')" "$v" "$p" "$label" "$w" "$base"
  done
  "$cluster_sh" loss "$name" all 0
done
