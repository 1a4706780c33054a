#!/usr/bin/env bash
# Integration test: an observer that joins after the world started still receives the map (transient-local
# history), in a private network namespace. usage: late_observer.sh --exe PURSUIT [--observer OTHER]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="" observer=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --observer) observer="$2"; shift 2 ;;
    *) echo "late_observer.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
observer="${observer:-$exe}"
work="$(mktemp -d /tmp/pursuit-late.XXXXXX)"
ns="pursuit-late-$$-$RANDOM"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns" 2>/dev/null || { echo "late_observer.sh: cannot create a network namespace: skipped" >&2; exit 77; }
ip netns exec "$ns" ip link set lo up
run() {
  ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}
# The world publishes the map and waits for agents that never come.
run "$exe" --log-level info world --scenario "$root/scenarios/paper.yaml" --domain 9 --startup-ms 120000 \
  > "$work/world.out" 2> "$work/world.err" &
# Join only once the world is up (a condition, with a deadline), then expect the map.
for _ in $(seq 1 200); do grep -q "waiting for" "$work/world.err" && break; sleep 0.1; done
grep -q "waiting for" "$work/world.err" || { echo "the world did not start" >&2; cat "$work/world.err" >&2; exit 1; }
out="$(timeout 60 ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
  CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$observer" view --domain 9 --once --timeout 30)"
echo "$out"
[ "$(echo "$out" | sed -n 1p)" = "map 80x80 scenario 'paper' obstacles 340" ] || { echo "unexpected observer output" >&2; exit 1; }
# The run's configuration comes with the map: the scenario's seed (7) and method (yamam).
echo "$out" | sed -n 2p | grep -q "^run seed 7 coalition yamam scenario digest [0-9a-f]*$" \
  || { echo "the map did not carry the run's configuration" >&2; exit 1; }
