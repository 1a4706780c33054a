#!/usr/bin/env bash
# Integration test: the largest things the wire carries, in a private network namespace. A world on a
# 1024x1024 scenario (bench/scale_scenario.py, 1048576 cells: the map travels in GridMap.cells_packed)
# publishes its map alone (no agents: none may start on a grid over 65534 cells yet), and `view --once`
# must report the scenario's obstacle count; then the largest world state (4096 agents, pursuit_bigsample)
# from a writer to a reader. With --other, every pair of vendors: this one to the other and back.
# usage: bigmap.sh --exe PURSUIT --sample BIGSAMPLE [--other OTHER_PURSUIT --other-sample OTHER_BIGSAMPLE]
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="" sample="" other="" other_sample=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --sample) sample="$2"; shift 2 ;;
    --other) other="$2"; shift 2 ;;
    --other-sample) other_sample="$2"; shift 2 ;;
    *) echo "bigmap.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
for f in "$exe" "$sample" ${other:+"$other"} ${other_sample:+"$other_sample"}; do
  [ -x "$f" ] || { echo "bigmap.sh: '$f' is not an executable (build both vendors first)" >&2; exit 2; }
done
work="$(mktemp -d /tmp/pursuit-bigmap.XXXXXX)"
ns="pursuit-bigmap-$$-$RANDOM"
cleanup() {
  ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
ip netns add "$ns" 2>/dev/null || { echo "bigmap.sh: cannot create a network namespace: skipped" >&2; exit 77; }
ip netns exec "$ns" ip link set lo up
run() {  # every process under a watchdog of its own
  timeout -k 5 90 ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}

scenario="$work/big.yaml"
python3 "$root/bench/scale_scenario.py" --width 1024 --height 1024 --pursuers 8 --evaders 2 --out "$scenario"
obstacles="$(python3 - "$scenario" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("map: |\n", 1)[1].splitlines()
print(sum(row.count("#") for row in lines[:1024]))
PY
)"
echo "scenario 1024x1024 with $obstacles obstacles ($(stat -c %s "$scenario") bytes of YAML)"

domain=11
# world_then_view WORLD VIEWER: the world publishes the map and waits; the viewer must report it.
world_then_view() {
  local world="$1" viewer="$2" tag="$3"
  domain=$((domain + 1))
  local started=$(date +%s%N)
  run "$world" --log-level info world --scenario "$scenario" --domain "$domain" --startup-ms 80000 \
    > "$work/world-$tag.out" 2> "$work/world-$tag.err" &
  local world_pid=$!
  for _ in $(seq 1 300); do grep -q "waiting for" "$work/world-$tag.err" && break; sleep 0.1; done
  grep -q "waiting for" "$work/world-$tag.err" || { echo "$tag: the world did not start" >&2; cat "$work/world-$tag.err" >&2; exit 1; }
  echo "$tag: the world loaded the scenario and published in $(( ($(date +%s%N) - started) / 1000000 )) ms"
  local out
  out="$(run "$viewer" view --domain "$domain" --once --timeout 30)" || { echo "$tag: the viewer failed" >&2; cat "$work/world-$tag.err" >&2; exit 1; }
  echo "$tag: $(echo "$out" | sed -n 1p)"
  [ "$(echo "$out" | sed -n 1p)" = "map 1024x1024 scenario 'scale-1024x1024-8p2e' obstacles $obstacles" ] ||
    { echo "$tag: unexpected viewer output (wanted $obstacles obstacles): $out" >&2; exit 1; }
  echo "$out" | sed -n 2p | grep -q "^run seed 7 coalition yamam scenario digest [0-9a-f]*$" ||
    { echo "$tag: the map did not carry the run's configuration: $out" >&2; exit 1; }
  echo "$out" | sed -n 2p >> "$work/digests"
  kill "$world_pid" 2>/dev/null || true
  wait "$world_pid" 2>/dev/null || true
}

# write_then_read WRITER READER: the largest world state, written once, read whole.
write_then_read() {
  local writer="$1" reader="$2" tag="$3"
  domain=$((domain + 1))
  run "$writer" --domain "$domain" --write --seconds 60 > "$work/write-$tag.out" 2>&1 &
  local writer_pid=$!
  for _ in $(seq 1 300); do grep -q "wrote a state" "$work/write-$tag.out" && break; sleep 0.1; done
  grep -q "wrote a state" "$work/write-$tag.out" || { echo "$tag: the writer did not write" >&2; cat "$work/write-$tag.out" >&2; exit 1; }
  local out
  out="$(run "$reader" --domain "$domain" --read --seconds 30)" || { echo "$tag: the reader failed" >&2; exit 1; }
  echo "$tag: $out"
  [ "$out" = "state agents 4096 captured 4096 refused 4096 as written" ] || { echo "$tag: unexpected: $out" >&2; exit 1; }
  kill "$writer_pid" 2>/dev/null || true
  wait "$writer_pid" 2>/dev/null || true
}

world_then_view "$exe" "$exe" "map same vendor"
write_then_read "$sample" "$sample" "state same vendor"
if [ -n "$other" ]; then
  world_then_view "$exe" "$other" "map to the other vendor"
  world_then_view "$other" "$exe" "map from the other vendor"
  write_then_read "$sample" "$other_sample" "state to the other vendor"
  write_then_read "$other_sample" "$sample" "state from the other vendor"
fi
# Every world sent the same scenario digest, whichever vendor wrote or read it.
[ "$(sort -u "$work/digests" | wc -l)" -eq 1 ] || { echo "the scenario digests differ:" >&2; cat "$work/digests" >&2; exit 1; }
echo "bigmap: ok"
