#!/usr/bin/env bash
# Integration tests of faults (DESIGN §5, §7): real processes over DDS — the world, 10 pursuers and 2
# evaders of scenarios/paper.yaml, each started here so that the test can kill one — in a private network
# namespace (only its own loopback: nothing leaves it), with a watchdog. Every wait polls a condition
# (the world's trace, which it flushes tick by tick, its log, a process's end) up to a deadline.
#
# usage: faults.sh --exe PURSUIT --case CASE
#   crash_two_pursuers  kill -9 two pursuers in groups at tick >= 5 of episode 1 (of 2): both lost in episode
#                       1, the running epoch reopened (rounds >= 2), every evader captured, the rest exit 0
#   rejoin              kill -9 a pursuer in episode 1 (of 3), start it again once the world lost it: lost in
#                       episode 1, on the grid from episode 2 on, every process exits 0
#   world_dies          an agent without a world exits 3 after --startup-ms; then kill -9 the world
#                       mid-episode: every agent exits 3 within --world-timeout-ms + a margin, saying why
#   crash_in_agreement  a pursuer started with PURSUIT_FAULT_CRASH_IN_AGREEMENT=2 dies between its advert and
#                       its proposal of task epoch 2: lost, the others decide without it, the run ends 0
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace (not root, no iproute2).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="" case_name=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --case) case_name="$2"; shift 2 ;;
    *) echo "faults.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "faults.sh: --exe '$exe' is not an executable" >&2; exit 2; }
case "$case_name" in
  crash_two_pursuers|rejoin|world_dies|crash_in_agreement) ;;
  *) echo "faults.sh: --case '$case_name': expected crash_two_pursuers, rejoin, world_dies or crash_in_agreement" >&2; exit 2 ;;
esac
scenario="$root/scenarios/paper.yaml"
pursuers=(0 1 2 3 4 5 6 7 8 9)
evaders=(100 101)
domain=17
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-faults-$case_name.XXXXXX")"
ns="pursuit-faults-$$-$RANDOM"
limit=90  # the watchdog: every process of the namespace is killed after this many seconds
# The world paced to 10 ms a tick (~300 ticks/s otherwise): a test acts on a given tick even on a loaded
# machine. The rejoin needs episode 1 to outlast a Fast DDS late joiner's discovery (~3 s): at 25 ms a tick
# it did not always once Q-learning caught faster (episode 1 ends ~40 ticks after the kill): 50 ms.
tick_ms=10
[ "$case_name" = rejoin ] && tick_ms=50
script=faults.sh fail_log="$work/world.err"
# The namespace with its watchdog and cleanup, fail, check, now_ms, on, wait_until, trace_now.
# shellcheck source=harness.sh
source "$root/tests/integration/harness.sh"

declare -A pid_of   # agent id (or "world") → pid
declare -A status_of  # → exit status, once collected
start_world() {  # start_world ARGS...; paced to $tick_ms a tick
  ( on "$exe" --log-level info world --scenario "$scenario" --domain "$domain" --out "$work/out" --min-tick-ms "$tick_ms" "$@" ) \
    > "$work/world.out" 2> "$work/world.err" &
  pid_of[world]=$!
}
start_agent() {  # start_agent ROLE ID [ENV=VALUE...] [-- ARGS...]; stderr in agent-ID.err (appended)
  local role="$1" id="$2"; shift 2
  local envs=() args=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do envs+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  args=("$@")
  ( on env "${envs[@]}" "$exe" --log-level warn agent --role "$role" --id "$id" --scenario "$scenario" \
    --domain "$domain" "${args[@]}" ) >> "$work/agent-$id.out" 2>> "$work/agent-$id.err" &
  pid_of[$id]=$!
}
start_all_agents() {  # start_all_agents [ARGS...]: every agent of the scenario
  for id in "${pursuers[@]}"; do start_agent pursuer "$id" -- "$@"; done
  for id in "${evaders[@]}"; do start_agent evader "$id" -- "$@"; done
}
kill_9() {  # kill_9 WHO...: SIGKILL to those processes, which must be pursuit itself (see on())
  local who
  for who in "$@"; do
    [ "$(cat /proc/"${pid_of[$who]}"/comm 2>/dev/null)" = "pursuit" ] || fail "$who: pid ${pid_of[$who]} is not a pursuit process"
  done
  for who in "$@"; do kill -9 "${pid_of[$who]}"; done
}
# Collects the exit status of `who` if it has ended; true when it has.
ended() {
  local who="$1" rc=0
  [ -n "${status_of[$who]:-}" ] && return 0
  kill -0 "${pid_of[$who]}" 2>/dev/null && return 1
  wait "${pid_of[$who]}" || rc=$?
  status_of[$who]=$rc
}
all_ended() { local who; for who in "$@"; do ended "$who" || return 1; done; }
# The world's last complete trace line as "EPISODE TICK", or nothing before the first (cheap: polled).
trace_tick() {
  local line
  line="$(tail -n 2 "$work/out/trace.jsonl.tmp" 2>/dev/null | grep '}$' | tail -n 1)" || true
  [[ "$line" =~ ^\{\"episode\":([0-9]+),\"tick\":([0-9]+), ]] && echo "${BASH_REMATCH[1]} ${BASH_REMATCH[2]}"
  return 0
}
at_tick() {  # the trace has reached tick $want_tick of episode $want_episode (or a later episode)
  local line e t; line="$(trace_tick)"
  [ -n "$line" ] || return 1
  read -r e t _ <<< "$line"
  [ "$e" -gt "$want_episode" ] || { [ "$e" -eq "$want_episode" ] && [ "$t" -ge "$want_tick" ]; }
}
reach() {  # reach EPISODE TICK SECONDS
  want_episode="$1" want_tick="$2"
  wait_until "$3" at_tick || fail "the world did not reach tick $2 of episode $1 within $3 s (trace: '$(trace_tick)')"
  local e t; read -r e t <<< "$(trace_tick)"
  # The run is fast (~300 ticks/s on one host): a test that polls too slowly is told so.
  [ "$e" -eq "$1" ] || fail "the run outpaced the test: waiting for tick $2 of episode $1, the world was at tick $t of episode $e"
}
world_log_has() { grep -q -- "$1" "$work/world.err"; }
agents() { echo "${pursuers[@]}" "${evaders[@]}"; }
expect_exit() {  # expect_exit STATUS SECONDS WHO...
  local want="$1" seconds="$2"; shift 2
  wait_until "$seconds" all_ended "$@" || fail "still running $seconds s later: $(for w in "$@"; do ended "$w" || printf '%s ' "$w"; done)"
  local who
  for who in "$@"; do
    [ "${status_of[$who]}" -eq "$want" ] || fail "$who exited with ${status_of[$who]}, not $want (its stderr: $(tail -n 3 "$work/agent-$who.err" 2>/dev/null))"
  done
  check "$* exited with $want"
}
world_then_agents_exit_0() {  # the world ends 0 within SECONDS; every agent but the killed ones then too
  wait_until "$1" ended world || fail "the world did not end within $1 s (trace: '$(trace_now)')"
  [ "${status_of[world]}" -eq 0 ] || fail "the world exited with ${status_of[world]}"
  check "the world exited 0"
  shift
  local survivors=() id
  for id in $(agents); do [[ " $* " == *" $id "* ]] || survivors+=("$id"); done
  expect_exit 0 15 "${survivors[@]}"
}
results() {  # results PYTHON: runs PYTHON with r = results.json, trace = the trace's lines
  python3 - "$work/out/results.json" "$work/out/trace.jsonl" "$@"
}

case "$case_name" in
  crash_two_pursuers)
    start_world --episodes 2
    start_all_agents
    reach 1 5 40
    read -r episode tick grouped <<< "$(trace_now)"
    set -- $grouped
    [ $# -ge 2 ] || fail "fewer than two pursuers in groups at tick $tick: '$grouped'"
    victims=("$1" "$2")
    kill_9 "$1" "$2"
    echo "killed pursuers ${victims[*]} (in groups) at tick $tick of episode $episode"
    world_then_agents_exit_0 60 "${victims[@]}"
    results "${victims[@]}" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
victims = sorted(int(v) for v in sys.argv[3:])
lost = {l["agent"]: l for l in r["lost"]}
def fail(why): sys.exit("faults.sh: crash_two_pursuers FAILED: " + why)
for v in victims:
    if v not in lost or lost[v]["episode"] != 1:
        fail(f"pursuer {v} is not recorded lost in episode 1: lost = {r['lost']}")
print("  ok: lost", [(l["agent"], l["episode"], l["tick"], l["silent_ms"]) for l in r["lost"]])
tick = min(lost[v]["tick"] for v in victims)
# The epoch running when the victims left the grid (at the end of `tick`); a capture at that tick or the
# next begins the next epoch from a state without them, which re-forms the groups as well.
running = [e for e in r["epochs"] if e["episode"] == 1 and e["start_tick"] < tick][-1]
print(f"  epoch {running['task_epoch']} (from tick {running['start_tick']}) was running at the loss: "
      f"rounds {running['rounds']}, deliveries {running['deliveries']}, view {running['view']}")
fresh = [e for e in r["epochs"] if e["episode"] == 1 and tick <= e["start_tick"] <= tick + 1
         and e["view"] and not set(victims) & set(e["view"])]
if running["rounds"] < 2 and not fresh:
    fail(f"the epoch running at the loss was not reopened: rounds {running['rounds']} (needs AgentNode to reopen "
         "an epoch when a decided member leaves the grid)")
if running["rounds"] >= 2:
    print("  ok: the survivors reopened the running epoch")
else:
    print(f"  ok: epoch {fresh[0]['task_epoch']} began at the loss's tick without them: view {fresh[0]['view']}")
for e in r["episodes"]:
    for evader, t in e["capture_times"].items():
        if t is None or t >= r["max_ticks"]:
            fail(f"evader {evader} not captured in episode {e['episode']}: {e['capture_times']}")
if sorted(r["episodes"][1]["absent"]) != victims:
    fail(f"episode 2 should begin without {victims}: absent = {r['episodes'][1]['absent']}")
print("  ok: every evader captured:", [e["capture_times"] for e in r["episodes"]], "; episode 2 without", victims)
PY
    ;;

  rejoin)
    start_world --episodes 3
    start_all_agents
    reach 1 5 40
    read -r episode tick grouped <<< "$(trace_now)"
    set -- $grouped
    victim="${1:-3}"
    kill_9 "$victim"
    ended "$victim" || true
    echo "killed pursuer $victim at tick $tick of episode $episode"
    # Restarted once the world has lost it: a process restarted within the lease of the one it replaces
    # may be heard under its id before the world notices (docs/decisions.md).
    wait_until 10 world_log_has "pursuer $victim lost" || fail "the world did not declare pursuer $victim lost within 10 s"
    unset "status_of[$victim]"
    start_agent pursuer "$victim"
    echo "started pursuer $victim again"
    wait_until 20 world_log_has "pursuer $victim is heard again" || fail "the world did not hear the restarted pursuer $victim"
    check "the world heard the restarted pursuer $victim"
    world_then_agents_exit_0 60
    results "$victim" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
trace = [json.loads(l) for l in open(sys.argv[2])]
victim = int(sys.argv[3])
def fail(why): sys.exit("faults.sh: rejoin FAILED: " + why)
lost = [l for l in r["lost"] if l["agent"] == victim]
if [l["episode"] for l in lost] != [1]:
    fail(f"pursuer {victim} should be lost once, in episode 1: lost = {r['lost']}")
print(f"  ok: pursuer {victim} lost in episode 1 at tick {lost[0]['tick']}")
def present(t): return any(a[0] == victim for a in t["agents"])
after = [t["tick"] for t in trace if t["episode"] == 1 and t["tick"] > lost[0]["tick"] and present(t)]
if after:
    fail(f"pursuer {victim} back on the grid in episode 1 (ticks {after[:5]}...)")
for episode in (2, 3):
    lines = [t for t in trace if t["episode"] == episode]
    if not lines or not all(present(t) for t in lines if t["tick"] == 0):
        fail(f"pursuer {victim} is not on the grid at the start of episode {episode}")
print(f"  ok: pursuer {victim} off the grid for the rest of episode 1, on it from episode 2 on")
if any(e["absent"] for e in r["episodes"]):
    fail(f"an episode began without someone: {[e['absent'] for e in r['episodes']]}")
PY
    ;;

  world_dies)
    # No world at all: waiting for the map, the agent gives up after --startup-ms.
    started=$(now_ms)
    start_agent pursuer 0 -- --startup-ms 2000
    expect_exit 3 8 0
    waited=$(( $(now_ms) - started ))
    grep -q "no world map for 2 s" "$work/agent-0.err" || fail "agent 0 did not say why it exited: $(cat "$work/agent-0.err")"
    check "an agent without a world exited 3 after $waited ms, saying: $(grep 'no world map' "$work/agent-0.err")"
    unset "status_of[0]"
    : > "$work/agent-0.err"
    start_world --episodes 5
    start_all_agents --world-timeout-ms 3000
    reach 1 5 40
    kill_9 world
    killed=$(now_ms)
    echo "killed the world at tick $(trace_now | cut -d' ' -f2) of episode 1"
    expect_exit 3 8 $(agents)
    took=$(( $(now_ms) - killed ))
    for id in $(agents); do
      grep -q "no world state for 3 s (the world stopped, or this host lost its way to it): exiting with status 3" \
        "$work/agent-$id.err" || fail "agent $id did not say why it exited: $(tail -n 3 "$work/agent-$id.err")"
    done
    check "all 12 agents exited 3 within $took ms of the world's death (--world-timeout-ms 3000), each saying why"
    ;;

  crash_in_agreement)
    victim=4
    start_world --episodes 2
    for id in "${pursuers[@]}"; do
      if [ "$id" -eq "$victim" ]; then start_agent pursuer "$id" PURSUIT_FAULT_CRASH_IN_AGREEMENT=2
      else start_agent pursuer "$id"; fi
    done
    for id in "${evaders[@]}"; do start_agent evader "$id"; done
    wait_until 60 ended "$victim" || fail "pursuer $victim did not crash in task epoch 2"
    [ "${status_of[$victim]}" -eq 137 ] || fail "pursuer $victim exited with ${status_of[$victim]}, not 137 (SIGKILL)"
    grep -q "PURSUIT_FAULT_CRASH_IN_AGREEMENT=2: advertised, killing itself" "$work/agent-$victim.err" \
      || fail "pursuer $victim did not die by the fault injection: $(tail -n 3 "$work/agent-$victim.err")"
    check "pursuer $victim killed itself between its advert and its proposal of epoch 2"
    world_then_agents_exit_0 60 "$victim"
    results "$victim" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
victim = int(sys.argv[3])
def fail(why): sys.exit("faults.sh: crash_in_agreement FAILED: " + why)
lost = [l for l in r["lost"] if l["agent"] == victim]
if not lost:
    fail(f"pursuer {victim} is not recorded lost: lost = {r['lost']}")
print(f"  ok: pursuer {victim} lost in episode {lost[0]['episode']} at tick {lost[0]['tick']}")
epoch = [e for e in r["epochs"] if e["task_epoch"] == 2]
if not epoch:
    fail("no task epoch 2 recorded")
e = epoch[0]
print(f"  epoch 2: rounds {e['rounds']}, view {e['view']}, deliveries {e['deliveries']}, groups {e['groups']}")
if e["rounds"] < 2 and victim in e["view"]:
    fail(f"epoch 2 was decided with pursuer {victim} in its view and without a second round")
if any(victim in g["pursuers"] for g in e["groups"]):
    fail(f"pursuer {victim} is in a group finally played in epoch 2: {e['groups']}")
print(f"  ok: the others decided epoch 2 without pursuer {victim}")
for ep in r["episodes"]:
    for evader, t in ep["capture_times"].items():
        if t is None or t >= r["max_ticks"]:
            fail(f"evader {evader} not captured in episode {ep['episode']}: {ep['capture_times']}")
print("  ok: every evader captured:", [ep["capture_times"] for ep in r["episodes"]])
PY
    ;;
esac
echo "faults.sh: $case_name passed"
