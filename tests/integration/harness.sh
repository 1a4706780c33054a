# shellcheck shell=bash
# Sourced by the fault tests (faults.sh, launch_faults.sh): a private network namespace (only its own
# loopback: nothing leaves it) with a watchdog, removed with every process in it on exit, and the helpers
# that run and poll DDS processes there.
#
# Set before sourcing: script (the caller's name, which begins its messages), case_name, work (the folder
# of the run: --out "$work/out"), ns (the namespace's name), limit (seconds before the watchdog kills every
# process of the namespace) and fail_log (the file whose last lines a failure shows, e.g. "$work/world.err").
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace (not root, no iproute2).
harness_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
harness_root="$(cd "$harness_dir/../.." && pwd)"
watchdog=""
failed=0
cleanup() {
  [ -n "$watchdog" ] && kill "$watchdog" 2>/dev/null || true
  ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  if [ "$failed" -ne 0 ] && [ -f "$fail_log" ]; then
    echo "--- $(basename "$fail_log" .err) stderr (last lines):" >&2; tail -n 30 "$fail_log" >&2
  fi
  if [ -n "${PURSUIT_KEEP_WORK:-}" ]; then echo "$script: kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
if ! ip netns add "$ns" 2>/dev/null; then
  echo "$script: cannot create a network namespace (needs root and iproute2): skipped" >&2
  exit 77
fi
ip netns exec "$ns" ip link set lo up
( trap 'kill "$sleeper" 2>/dev/null; exit 0' TERM
  sleep "$limit" & sleeper=$!
  wait "$sleeper"
  echo "$script: watchdog: $case_name still running after $limit s; killing it" >&2
  ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null ) > /dev/null &
watchdog=$!

fail() { failed=1; echo "$script: $case_name FAILED: $*" >&2; exit 1; }
check() { echo "  ok: $*"; }
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
# Replaces the (sub)shell by COMMAND in the namespace: `ip netns exec` and `env` exec too, so that in
# `( on ... ) &` $! is the pid of the pursuit process itself, the one a test kills. Fast DDS over UDP only
# (fastdds-udp.xml beside this file says why), Cyclone DDS as config/cyclonedds/localhost.xml.
on() { exec ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$harness_dir/fastdds-udp.xml" \
         CYCLONEDDS_URI="file://$harness_root/config/cyclonedds/localhost.xml" "$@"; }
# wait_until SECONDS COMMAND...: polls COMMAND every 50 ms; false when SECONDS pass first.
wait_until() {
  local deadline=$(( $(now_ms) + $1 * 1000 )); shift
  until "$@"; do
    [ "$(now_ms)" -gt "$deadline" ] && return 1
    sleep 0.05
  done
}
# The world's last complete trace line as "EPISODE TICK P P ...": its pursuers in groups (role 0, group
# >= 0, from the agents' [id, role, x, y, group]); nothing before the first line.
trace_now() {
  local line ids
  line="$(tail -n 2 "$work/out/trace.jsonl.tmp" 2>/dev/null | grep '}$' | tail -n 1)" || true
  [[ "$line" =~ ^\{\"episode\":([0-9]+),\"tick\":([0-9]+), ]] || return 0
  ids="$(grep -oE '\[[0-9]+,0,[0-9]+,[0-9]+,[0-9]+\]' <<< "$line" | cut -d, -f1 | tr -d '[' | tr '\n' ' ')" || true
  echo "${BASH_REMATCH[1]} ${BASH_REMATCH[2]} $ids"
}
