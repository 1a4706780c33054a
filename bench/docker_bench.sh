#!/usr/bin/env bash
# The cost of containers (docs/benchmarks.md): the paper experiment as `docker-compose up` of
# docker/docker-compose.yml (one container per process, a bridge network) against `pursuit launch` of the
# same episodes (processes in a private network namespace), alternately, RUNS times per vendor (default 3).
# Wall time from start to the world's end, the world's own run time (first to last tick: results.json's
# wall_us), and the ratio compose / launch of the medians. Both on this machine, in one run.
# usage: bench/docker_bench.sh [EPISODES]    (root; after ./run.sh build and the docker.image tests, which
#   build pursuit:fastdds and pursuit:cyclonedds on scripts/docker-engine.sh)
#   RUNS=3  VENDORS="fastdds cyclonedds"
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-40}"
runs="${RUNS:-3}"
vendors="${VENDORS:-fastdds cyclonedds}"
work="$(mktemp -d /tmp/pursuit-docker-bench.XXXXXX)"
ns="pursuit-dkbench-$$"     # the engine's namespace (compose)
lns="pursuit-lbench-$$"     # launch's namespace
project="pursuit-bench-$$"
compose() { docker-compose -p "$project" -f "$root/docker/docker-compose.yml" "$@"; }
cleanup() {
  [ -n "${DOCKER_HOST:-}" ] && compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  bash "$root/scripts/docker-engine.sh" down || true
  ip netns pids "$lns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
  ip netns del "$lns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
export "$(bash "$root/scripts/docker-engine.sh" up --netns "$ns")"
ip netns add "$lns"
ip netns exec "$lns" ip link set lo up
now_ms() { date +%s%3N; }

rows="$work/rows.jsonl"
for ((run = 1; run <= runs; run++)); do
  for v in $vendors; do
    docker image inspect "pursuit:$v" >/dev/null || { echo "docker_bench.sh: no image pursuit:$v (run ctest -R docker.image)" >&2; exit 1; }
    for mode in compose launch; do
      out="$work/$v-$mode-$run"
      mkdir -p "$out"
      t0=$(now_ms)
      if [ "$mode" = compose ]; then
        PURSUIT_DDS="$v" PURSUIT_EPISODES="$episodes" compose up -d --no-build > "$out/up.log" 2>&1
        world="$(compose ps -q world)"
        timeout 600 docker wait "$world" > "$out/rc"
        t1=$(now_ms)
        docker cp "$world:/data/results/results.json" "$out/results.json"
        PURSUIT_DDS="$v" compose down --volumes --timeout 5 > /dev/null 2>&1
        [ "$(cat "$out/rc")" = 0 ] || { echo "docker_bench.sh: $v compose run $run: the world exited $(cat "$out/rc")" >&2; exit 1; }
      else
        timeout -k 5 600 ip netns exec "$lns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
          CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$root/build/$v/cli/pursuit" --log-level error \
          launch --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --domain 24 --out "$out" --timeout 540 \
          > /dev/null 2> "$out/err" || { echo "docker_bench.sh: $v launch run $run failed: $(tail -n 1 "$out/err")" >&2; exit 1; }
        t1=$(now_ms)
      fi
      python3 - "$out/results.json" "$v" "$mode" "$run" "$((t1 - t0))" "$episodes" >> "$rows" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
if r["lost"]: sys.exit(f"docker_bench.sh: {sys.argv[2]} {sys.argv[3]} run {sys.argv[4]} lost agents: {r['lost']}")
if len(r["episodes"]) != int(sys.argv[6]): sys.exit("docker_bench.sh: not every episode played")
run_s = sum(e["wall_us"] for e in r["episodes"]) / 1e6
print(json.dumps({"vendor": sys.argv[2], "mode": sys.argv[3], "run": int(sys.argv[4]),
                  "wall_s": int(sys.argv[5]) / 1000, "run_s": run_s,
                  "digests": [e["digest"] for e in r["episodes"]]}))
PY
    done
  done
done

python3 - "$rows" "$episodes" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print(f"{sys.argv[2]} episodes of paper.yaml, medians of {max(r['run'] for r in rows)} alternating runs")
print("| vendor | compose: wall s | launch: wall s | ratio | compose: world's run s | launch: world's run s | ratio | digests |")
print("|---|---|---|---|---|---|---|---|")
for v in sorted({r["vendor"] for r in rows}):
    c = [r for r in rows if r["vendor"] == v and r["mode"] == "compose"]
    l = [r for r in rows if r["vendor"] == v and r["mode"] == "launch"]
    med = lambda xs, k: statistics.median(x[k] for x in xs)
    same = all(x["digests"] == c[0]["digests"] for x in c + l)
    print(f"| {v} | {med(c,'wall_s'):.1f} | {med(l,'wall_s'):.1f} | {med(c,'wall_s')/med(l,'wall_s'):.2f} | "
          f"{med(c,'run_s'):.1f} | {med(l,'run_s'):.1f} | {med(c,'run_s')/med(l,'run_s'):.2f} | {'equal' if same else 'DIFFER'} |")
PY
