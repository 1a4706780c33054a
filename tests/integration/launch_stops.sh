#!/usr/bin/env bash
# Integration test: `pursuit launch --timeout` stops its children even when one ignores SIGTERM — launch
# kills it after the grace period, exits 1 and leaves no process behind. In a private network namespace
# (the world is a real DDS process); the agents are a script that ignores SIGTERM.
# usage: launch_stops.sh --exe PURSUIT
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    *) echo "launch_stops.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
work="$(mktemp -d /tmp/pursuit-stops.XXXXXX)"
ns="pursuit-stops-$$-$RANDOM"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns" 2>/dev/null || { echo "launch_stops.sh: cannot create a network namespace: skipped" >&2; exit 77; }
ip netns exec "$ns" ip link set lo up
# An agent stuck where SIGTERM cannot reach its loop: it ignores the signal and writes its pid.
cat > "$work/stubborn" <<SH
#!/usr/bin/env bash
trap '' TERM
echo \$\$ >> "$work/pids"
while :; do sleep 1; done
SH
chmod +x "$work/stubborn"
set +e
timeout 60 ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
  CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" \
  "$exe" launch --scenario "$root/scenarios/paper.yaml" --episodes 1 --domain 11 --out "$work/out" \
  --agent-exe "$work/stubborn" --timeout 2 2> "$work/err"
rc=$?
set -e
cat "$work/err"
[ "$rc" -eq 1 ] || { echo "expected exit 1 from launch, got $rc" >&2; exit 1; }
grep -q -- "--timeout 2 s reached" "$work/err" || { echo "no timeout message" >&2; exit 1; }
grep -q "after SIGTERM; killed" "$work/err" || { echo "no kill message" >&2; exit 1; }
[ "$(wc -l < "$work/pids")" -eq 12 ] || { echo "expected 12 agents started" >&2; exit 1; }
while read -r pid; do
  if kill -0 "$pid" 2>/dev/null; then echo "agent process $pid still alive" >&2; exit 1; fi
done < "$work/pids"
echo "launch stopped all 12 stubborn agents"
