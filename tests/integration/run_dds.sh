#!/usr/bin/env bash
# Integration test: the world and one process per agent over real DDS (`pursuit launch`), in a private
# network namespace (only its own loopback: nothing leaves it, and both vendors discover each other there),
# compared digest by digest with `pursuit sim` on the same scenario, seed and episodes.
#
# usage: run_dds.sh --exe PURSUIT [--other OTHER_PURSUIT] [--episodes N] [--spawn random] [--name NAME] [--min-tick-ms MS]
#   --other: run the odd pursuers and the evaders from OTHER (a build against the other DDS vendor).
#   --inject INJECT [--flood N]: a hostile participant (pursuit_inject) on the run's domain, which also
#     writes N bad world states at once; the run must refuse everything, log a line a second at most per
#     sender and reason, count the refusals in results.json, and give the digests of `sim`.
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace (not root, no iproute2).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="" other="" inject="" flood=0 episodes=2 spawn=scenario name=run min_tick_ms=0
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --other) other="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    --spawn) spawn="$2"; shift 2 ;;
    --name) name="$2"; shift 2 ;;
    --inject) inject="$2"; shift 2 ;;
    --flood) flood="$2"; shift 2 ;;
    --min-tick-ms) min_tick_ms="$2"; shift 2 ;;
    *) echo "run_dds.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "run_dds.sh: --exe '$exe' is not an executable" >&2; exit 2; }
if [ -n "$other" ] && [ ! -x "$other" ]; then
  echo "run_dds.sh: --other '$other' is not an executable (build the other vendor first)" >&2; exit 2
fi
scenario="$root/scenarios/paper.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-it-$name.XXXXXX")"
ns="pursuit-it-$$-$RANDOM"
cleanup() {
  ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if ! ip netns add "$ns" 2>/dev/null; then
  echo "run_dds.sh: cannot create a network namespace (needs root and iproute2): skipped" >&2
  exit 77
fi
ip netns exec "$ns" ip link set lo up

"$exe" sim --scenario "$scenario" --episodes "$episodes" --spawn "$spawn" --out "$work/sim" > "$work/sim.txt"

args=(launch --scenario "$scenario" --episodes "$episodes" --spawn "$spawn" --domain 7 --out "$work/dds" --timeout 240)
[ -n "$other" ] && args+=(--agent-exe "odd=$other" --agent-exe "100,101=$other")
[ "$min_tick_ms" -gt 0 ] && args+=(--min-tick-ms "$min_tick_ms")
env_ns=(ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml"
        CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml")
if [ -n "$inject" ]; then  # the hostile participant joins the domain before the run and stays to its end
  timeout -k 5 250 "${env_ns[@]}" "$inject" --domain 7 --seconds 240 --flood "$flood" > "$work/inject.txt" 2>&1 &
  # The run starts once the injector's participant is up (its start, with the vendor's type registration,
  # can outlast a world's 1 s run), so that it is discovered with the run's first participants.
  for _ in $(seq 1 200); do grep -q "pursuit_inject: on domain" "$work/inject.txt" && break; sleep 0.05; done
  grep -q "pursuit_inject: on domain" "$work/inject.txt" ||
    { echo "run_dds.sh: the injector did not start within 10 s" >&2; cat "$work/inject.txt" >&2; exit 1; }
fi
# The watchdog: launch stops every child and fails after --timeout; `timeout` stops launch itself.
status=0
timeout -k 5 260 ip netns exec "$ns" env \
  FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
  CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" \
  "$exe" --log-level warn "${args[@]}" > "$work/launch.txt" 2> "$work/launch.err" || status=$?
if [ "$status" -ne 0 ]; then
  echo "run_dds.sh: pursuit launch exited with $status" >&2
  tail -n 30 "$work/launch.err" >&2
  exit 1
fi
show_logs() { echo "--- launch stderr (last lines):" >&2; tail -n 40 "$work/launch.err" >&2; }
trap 'status=$?; [ $status -ne 0 ] && [ -f "$work/launch.err" ] && show_logs; cleanup' EXIT
python3 - "$work/sim/results.json" "$work/dds/results.json" <<'PY'
import json, sys
sim, dds = (json.load(open(p)) for p in sys.argv[1:3])
# launch exits 0 when agents died during the run; then the run is not the one sim played.
if dds["lost"]:
    sys.exit("agents lost during the DDS run (launch exited 0 with them in results.json lost[]), so its digests "
             f"cannot be those of pursuit sim: {dds['lost']}")
a = [e["digest"] for e in sim["episodes"]]
b = [e["digest"] for e in dds["episodes"]]
print("sim digests:", a)
print("dds digests:", b)
if a != b:
    sys.exit("trajectory digests differ between pursuit sim and the DDS run")
for key in ("mean_capture_time", "capture_rate"):
    if abs(sim["summary"][key] - dds["summary"][key]) > 1e-9:
        sys.exit(f"summary.{key} differs: {sim['summary'][key]} vs {dds['summary'][key]}")
rounds = [e["rounds"] for e in dds["epochs"]]
if min(rounds) < 1:
    sys.exit(f"an epoch without a commit seen by the world: {rounds}")
print("epochs (rounds, agreement_us):", [(e["rounds"], e["agreement_us"]) for e in dds["epochs"]])
PY
if [ -n "$inject" ]; then
  wait || true
  cat "$work/inject.txt"
  grep -q "hostile messages" "$work/inject.txt" || { echo "the injector did not run" >&2; exit 1; }
  if grep -q " over 0 states" "$work/inject.txt"; then
    echo "the hostile participant saw no world state (not discovered before the run ended): nothing was tested" >&2
    exit 1
  fi
  lines=$(grep -c "refused" "$work/launch.err" || true)
  python3 - "$work/dds/results.json" "$lines" "$flood" "$(wc -c < "$work/launch.err")" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
lines, flood, log_bytes = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
refused = r["refused"]
print(f"refusals counted: {refused['total']} (world: {refused['world']}; agents: {refused['agents']}); "
      f"refusal lines logged: {lines}; log {log_bytes} bytes; other worlds: {r['other_worlds']}")
if lines == 0 or refused["total"] == 0:
    sys.exit("no refusal was logged or counted")
if not refused["agents"]:
    sys.exit("no agent reported a refusal (forged world states, the second world's map)")
if not r["other_worlds"]:
    sys.exit("the world did not report the second world on its domain")
if flood:
    # The writer keeps the last sample only (keep-last 1, DESIGN §7): how much of a flood reaches the readers
    # is the transport's affair; what reaches them is refused and counted, by the thousand. 13 processes, a
    # dozen reasons, one line a second per sender and reason: a few hundred lines at most.
    if refused["total"] < 1000:
        sys.exit(f"the flood of {flood} samples did not reach the agents: only {refused['total']} refusals counted")
    if lines > 2000 or log_bytes > 2_000_000:
        sys.exit(f"the log is not rate-limited: {lines} refusal lines, {log_bytes} bytes")
PY
fi
echo "run_dds.sh: $name passed"
