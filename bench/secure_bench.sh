#!/usr/bin/env bash
# DDS Security's cost (docs/security.md, docs/benchmarks.md): the paper scenario launched plain and with
# --secure, alternately in the same private network namespace, RUNS times per vendor (default 3); the
# agreement latency (median over the epochs after the first, which includes discovery) and the lockstep
# ticks/s (median over episodes) of each launch, as bench/dds_bench.sh takes them; the tables give the
# median over runs. Certificates made by scripts/make-certs.sh into a temporary folder.
# usage: bench/secure_bench.sh [EPISODES]    (run as root after ./run.sh build)
#   RUNS=3  VENDORS="fastdds cyclonedds"
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-8}"
runs="${RUNS:-3}"
vendors="${VENDORS:-fastdds cyclonedds}"
work="$(mktemp -d /tmp/pursuit-secure-bench.XXXXXX)"
ns="pursuit-secbench-$$"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
"$root/scripts/make-certs.sh" --out "$work/certs" > /dev/null

lost_agents() { python3 "$root/bench/lost_agents.py" "$1"; }  # RESULTS: empty, or which agents the run lost

rows="$work/rows.jsonl"
for ((run = 1; run <= runs; run++)); do
  for v in $vendors; do
    for mode in plain secure; do
      out="$work/$v-$mode-$run"
      secure=()
      [ "$mode" = secure ] && secure=(--secure "$work/certs")
      if ! timeout -k 5 300 ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
          CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$root/build/$v/cli/pursuit" --log-level error \
          launch --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --domain 23 --out "$out" --timeout 240 \
          "${secure[@]}" > /dev/null 2> "$out.err"; then
        echo "secure_bench.sh: $v $mode run $run failed: $(grep -m1 -E 'refusing|exited' "$out.err" || tail -n1 "$out.err")" >&2
        echo "{\"vendor\": \"$v\", \"mode\": \"$mode\", \"run\": $run, \"failed\": true}" >> "$rows"
        continue
      fi
      # launch exits 0 when agents died during the run; their losses (in lost[]) make the run another one.
      lost="$(lost_agents "$out/results.json")"
      if [ -n "$lost" ]; then
        echo "secure_bench.sh: $v $mode run $run lost agents during the run: $lost; counted as a failed launch" \
          "(its figures are not those of the paper scenario with every agent)" >&2
        echo "{\"vendor\": \"$v\", \"mode\": \"$mode\", \"run\": $run, \"failed\": true}" >> "$rows"
        continue
      fi
      python3 - "$out/results.json" "$v" "$mode" "$run" >> "$rows" <<'PY'
import json, statistics, sys
r = json.load(open(sys.argv[1]))
e = r["epochs"][1:]
rates = [x["ticks"] / (x["wall_us"] / 1e6) for x in r["episodes"] if x["wall_us"] > 0]
print(json.dumps({"vendor": sys.argv[2], "mode": sys.argv[3], "run": int(sys.argv[4]), "failed": False,
                  "latency_us": statistics.median(x["agreement_us"] for x in e),
                  "first_us": r["epochs"][0]["agreement_us"], "ticks_per_s": statistics.median(rates),
                  "digests": [x["digest"] for x in r["episodes"]]}))
PY
    done
  done
done

python3 - "$rows" "$episodes" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
med = statistics.median
print(f"{sys.argv[2]} episodes per launch, {max(r['run'] for r in rows)} runs per vendor and mode, plain and secure alternating")
print()
print("| vendor | mode | agreement median (median of runs) | per run | ticks/s (median of runs) | per run | failed launches | digests as plain |")
print("|---|---|---|---|---|---|---|---|")
for v in ("fastdds", "cyclonedds"):
    plain = [r for r in rows if r["vendor"] == v and r["mode"] == "plain" and not r["failed"]]
    for mode in ("plain", "secure"):
        rs = [r for r in rows if r["vendor"] == v and r["mode"] == mode]
        ok = [r for r in rs if not r["failed"]]
        if not rs: continue
        same = all(r["digests"] == plain[0]["digests"] for r in ok) if plain and ok else None
        lat = f"{med(r['latency_us'] for r in ok) / 1000:.2f} ms" if ok else "—"
        tps = f"{med(r['ticks_per_s'] for r in ok):.0f}" if ok else "—"
        lats = ", ".join("%.1f" % (r["latency_us"] / 1000) for r in ok)
        rates = ", ".join("%.0f" % r["ticks_per_s"] for r in ok)
        verdict = "yes" if same else "—" if same is None else "NO"
        print(f"| {v} | {mode} | {lat} | {lats} | {tps} | {rates} | {len(rs) - len(ok)} of {len(rs)} | {verdict} |")
PY
