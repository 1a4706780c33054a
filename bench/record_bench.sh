#!/usr/bin/env bash
# What recording a run costs the run, both vendors, in a private network namespace, RUNS times (default 5),
# in the manner of bench/view_bench.sh: the two cases of each run one after the other, each run beginning
# with the other case:
#   bare    the paper scenario's lockstep ticks/s (launch, EPISODES fixed-start episodes), nobody recording;
#   record  the same with `pursuit record` on the domain (every topic, the derived channels, to MCAP).
# Each case's figure is the median over its episodes of ticks / wall time; the ratio is per run (against that
# run's bare case), the table gives the medians over runs. Also the recording's size per 1,000 ticks and how
# it divides between the channels (from the last run's file of each vendor), and the recorder's CPU time.
# usage: bench/record_bench.sh [EPISODES]   (as root, after ./run.sh build)
#   RUNS=5  VENDORS="fastdds cyclonedds"
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-40}"
runs="${RUNS:-5}"
vendors="${VENDORS:-fastdds cyclonedds}"
work="$(mktemp -d /tmp/pursuit-record-bench.XXXXXX)"
ns="pursuit-record-bench-$$"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
in_ns() {
  ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}
rate() {  # the median over episodes of ticks/s of a results.json
  python3 -c 'import json,statistics,sys; r=json.load(open(sys.argv[1]))
assert not r["lost"], r["lost"]
print(statistics.median(e["ticks"] / (e["wall_us"] / 1e6) for e in r["episodes"]))' "$1"
}
ticks() { python3 -c 'import json,sys; print(sum(e["ticks"] for e in json.load(open(sys.argv[1]))["episodes"]))' "$1"; }
launch() {  # launch EXE OUT
  in_ns "$1" launch --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --domain 22 --out "$2" \
    --timeout 600 > /dev/null 2> "$2.err"
}

# One case: the run's ticks/s into $rate; with `record`, the recorder's CPU seconds into $cpu.
play_case() {  # play_case CASE EXE VENDOR
  local case="$1" exe="$2" v="$3" recorder=""
  cpu=0
  if [ "$case" = record ]; then
    ( exec ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
        CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" \
        /usr/bin/time -f "%U %S" -o "$work/record.time" "$exe" record --domain 22 --out "$work/$v.mcap" --timeout 600 > /dev/null 2> "$work/record.err" ) &
    recorder=$!
    for _ in $(seq 1 100); do [ -s "$work/$v.mcap" ] && break; sleep 0.1; done
  fi
  launch "$exe" "$work/$case"
  rate="$(rate "$work/$case/results.json")"
  if [ -n "$recorder" ]; then
    wait "$recorder" || { echo "record_bench.sh: record exited $?: $(cat "$work/record.err")" >&2; exit 1; }
    cpu="$(awk '{print $1 + $2}' "$work/record.time")"  # user + system seconds
    cp "$work/$case/results.json" "$work/$v.results.json"
  fi
}

rows="$work/rows.jsonl"
cases=(bare record)
for run in $(seq 1 "$runs"); do
  for v in $vendors; do
    exe="$root/build/$v/cli/pursuit"
    shift_by=$(( (run - 1) % 2 ))
    order=("${cases[@]:shift_by}" "${cases[@]:0:shift_by}")
    for c in "${order[@]}"; do
      play_case "$c" "$exe" "$v"
      echo "{\"vendor\": \"$v\", \"run\": $run, \"case\": \"$c\", \"rate\": $rate, \"cpu_s\": $cpu}" >> "$rows"
      tail -n 1 "$rows" >&2
    done
  done
done
for v in $vendors; do
  echo "{\"vendor\": \"$v\", \"file\": \"$work/$v.mcap\", \"ticks\": $(ticks "$work/$v.results.json")}" >> "$rows"
done

python3 - "$rows" <<'PY'
import json, statistics, struct, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
m = statistics.median
print("| vendor | nobody recording, ticks/s | + pursuit record, ticks/s | ratio (median of per-run ratios) | per-run ratios | recorder CPU s |")
print("|---|---|---|---|---|---|")
for v in sorted({r["vendor"] for r in rows if "case" in r}):
    of = lambda c: [r for r in rows if r.get("vendor") == v and r.get("case") == c]
    ratios = [r["rate"] / next(b["rate"] for b in of("bare") if b["run"] == r["run"]) for r in of("record")]
    print(f"| {v} | {m(x['rate'] for x in of('bare')):.0f} | {m(x['rate'] for x in of('record')):.0f} | "
          f"{m(ratios):.3f} | {', '.join(f'{x:.3f}' for x in ratios)} | {m(x['cpu_s'] for x in of('record')):.2f} |")
for f in (r for r in rows if "file" in r):
    data = open(f["file"], "rb").read()
    at, names, per = 8, {}, {}
    while at + 9 <= len(data) - 8:
        op, length = data[at], struct.unpack_from("<Q", data, at + 1)[0]
        if op == 4:
            cid, _, n = struct.unpack_from("<HHI", data, at + 9)
            names[cid] = data[at + 17:at + 17 + n].decode()
        if op == 5:
            cid = struct.unpack_from("<H", data, at + 9)[0]
            c = per.setdefault(cid, [0, 0])
            c[0] += 1
            c[1] += 9 + length
        if op == 0x0F:
            break
        at += 9 + length
    k = 1000 / f["ticks"]
    print(f"\n{f['vendor']}: {len(data) / 1e6:.2f} MB for {f['ticks']} ticks: {len(data) * k / 1024:.0f} KiB per 1,000 ticks")
    print("| channel | messages per 1,000 ticks | KiB per 1,000 ticks | share |")
    print("|---|---|---|---|")
    total = sum(c[1] for c in per.values())
    for cid in sorted(per):
        n, b = per[cid]
        print(f"| {names.get(cid, cid)} | {n * k:.0f} | {b * k / 1024:.1f} | {100 * b / total:.1f} % |")
PY
