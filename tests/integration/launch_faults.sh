#!/usr/bin/env bash
# Integration tests of `pursuit launch` as a supervisor (docs/decisions.md, "launch supervises"): kill -9 two
# of the ten pursuer processes of a launch of scenarios/paper.yaml mid-run, in a private network namespace
# (only its own loopback), with a watchdog. Every wait polls a condition (the world's trace, which it
# flushes tick by tick, launch's log, launch's end) up to a deadline.
#
# usage: launch_faults.sh --exe PURSUIT --case CASE
#   lost     without --restart: launch says which agents died and how, the run goes on and ends, launch
#            exits 0; results.json records both lost in episode 1 and every later episode without them
#   restart  --restart on-failure: both are started again with their ids and the same arguments, the
#            world hears them again, they are lost once (episode 1) and on the grid again from a later
#            episode start to the end; launch exits 0
#   world_dies  (with --restart on-failure) kill -9 the world mid-run: launch says so, stops every agent
#            and exits 1; nothing is restarted, no process is left
#   refused  an agent exits 2 (a refusal to join, bad arguments): launch says so and stops the run (exit 1)
#            at once, instead of the world waiting --startup-ms for it; its SIGTERM ends even the agents
#            still starting (none is killed 5 s later)
#   crash_loop  --restart on-failure:2 and an agent that exits 1 at once: started again twice with the same
#            arguments, 2 s then 4 s later (the backoff), then left out: launch says that the run has not
#            begun and that the world refuses it without that agent at --startup-ms (not that the world
#            declares it lost); the world does so, and launch exits 1 saying so
#   launch_killed  kill -9 launch itself mid-run: every child it had (the world and the 12 agents, their
#            pids and start times recorded before the kill) ends within 15 s (SIGTERM from the kernel,
#            PR_SET_PDEATHSIG)
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace (not root, no iproute2).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="" case_name=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --case) case_name="$2"; shift 2 ;;
    *) echo "launch_faults.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "launch_faults.sh: --exe '$exe' is not an executable" >&2; exit 2; }
case "$case_name" in
  lost|restart|world_dies|refused|crash_loop|launch_killed) ;;
  *) echo "launch_faults.sh: --case '$case_name': expected lost, restart, world_dies, refused, crash_loop or launch_killed" >&2; exit 2 ;;
esac
scenario="$root/scenarios/paper.yaml"
domain=21
# 8 episodes paced at 20 ms a tick (~90 ticks, ~2 s an episode): the kill falls in episode 1 on a loaded
# machine too, and a restarted pursuer (2 s after its death, then discovery: up to ~3 s for a Fast DDS late
# joiner) has several episode starts left to rejoin at.
episodes=8
tick_ms=20
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-launch-$case_name.XXXXXX")"
ns="pursuit-launch-$$-$RANDOM"
limit=100  # the watchdog: every process of the namespace is killed after this many seconds
script=launch_faults.sh fail_log="$work/launch.err"
# The namespace with its watchdog and cleanup, fail, check, now_ms, on, wait_until, trace_now.
# shellcheck source=harness.sh
source "$root/tests/integration/harness.sh"

launch_status=""
launch_ended() {  # collects launch's exit status once it has ended
  [ -n "$launch_status" ] && return 0
  kill -0 "$launch_pid" 2>/dev/null && return 1
  local rc=0; wait "$launch_pid" 2>/dev/null || rc=$?  # no "Killed" line of the shell for launch_killed
  launch_status=$rc
}
at_tick_5() {
  local e t; read -r e t _ <<< "$(trace_now)"
  [ -n "$e" ] && { [ "$e" -gt 1 ] || [ "$t" -ge 5 ]; }
}
log_has() { grep -q -- "$1" "$work/launch.err"; }
# The pid of launch's child playing pursuer ID (its command line: ... agent --role pursuer --id ID ...).
pursuer_pid() {
  local pid
  for pid in $(ps -o pid= --ppid "$launch_pid"); do
    tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | grep -q -- " agent --role pursuer --id $1 " && { echo "$pid"; return 0; }
  done
  return 1
}
cmdline() { tr '\0' ' ' < "/proc/$1/cmdline"; }

start_launch() {  # start_launch [ARGS...]: launch with these options too, in the background
  local args=(--log-level warn launch --scenario "$scenario" --episodes "$episodes" --domain "$domain"
              --out "$work/out" --min-tick-ms "$tick_ms" --timeout 80 --quiet "$@")
  # `exec`s all the way down (on), so that $! is launch itself.
  ( on "$exe" "${args[@]}" ) > "$work/launch.out" 2> "$work/launch.err" &
  launch_pid=$!
}
reach_tick_5() {
  wait_until 60 at_tick_5 || fail "the world did not reach tick 5 of episode 1 within 60 s (trace: '$(trace_now)')"
  read -r episode tick grouped <<< "$(trace_now)"
  [ "$episode" -eq 1 ] || fail "the run outpaced the test: the world was at tick $tick of episode $episode"
}
no_process_left() {
  [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] || fail "processes left in the namespace after launch ended: $(ip netns pids "$ns" | tr '\n' ' ')"
  check "no process left behind"
}

# A process is gone once /proc has no such pid, or a zombie (its new parent may never reap it), or another
# process with that pid (its start time, field 22 of /proc/PID/stat, differs from the one recorded).
start_time() { sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f20 || true; }
gone() {
  local pid=$1 stat
  stat="$(sed 's/^.*) //' "/proc/$pid/stat" 2>/dev/null)" || return 0
  [ -z "$stat" ] || [ "${stat%% *}" = Z ] || [ "$(cut -d' ' -f20 <<< "$stat")" != "${child_start[$pid]}" ]
}
all_gone() {
  local pid
  for pid in "${!child_start[@]}"; do gone "$pid" || return 1; done
}
alive() {
  local pid left=()
  for pid in "${!child_start[@]}"; do gone "$pid" || left+=("$pid ($(cmdline "$pid" | cut -c1-80))"); done
  echo "${left[*]}"
}

case "$case_name" in
  launch_killed)
    start_launch
    reach_tick_5
    declare -A child_start
    for pid in $(ps -o pid= --ppid "$launch_pid"); do
      if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = pursuit ]; then child_start[$pid]="$(start_time "$pid")"; fi
    done
    agents=$(grep -cE '^\s*- *\{id:' "$scenario")
    [ "${#child_start[@]}" -eq $(( agents + 1 )) ] \
      || fail "launch had ${#child_start[@]} pursuit children, not the world and $agents agents: ${!child_start[*]}"
    kill -9 "$launch_pid"
    killed=$(now_ms)
    echo "killed launch (pid $launch_pid) at tick $tick of episode 1; its children: ${!child_start[*]}"
    wait_until 5 launch_ended || fail "launch (pid $launch_pid) did not end within 5 s of its SIGKILL"
    [ "$launch_status" -eq 137 ] || fail "launch ended with $launch_status, not 137 (SIGKILL)"
    wait_until 15 all_gone || fail "children of launch still running 15 s after launch was killed: $(alive)"
    check "the world and $agents agents ended $(( $(now_ms) - killed )) ms after launch was killed -9"
    echo "launch_faults.sh: $case_name passed"
    exit 0
    ;;
  world_dies)
    start_launch --restart on-failure
    reach_tick_5
    world_pid="$(ps -o pid=,args= --ppid "$launch_pid" | awk '/ world --scenario /{print $1}')"
    [ -n "$world_pid" ] && [ "$(cat "/proc/$world_pid/comm")" = pursuit ] || fail "no world among launch's children"
    kill -9 "$world_pid"
    echo "killed the world (pid $world_pid) at tick $tick of episode 1"
    wait_until 15 launch_ended || fail "launch did not end within 15 s of the world's death"
    [ "$launch_status" -eq 1 ] || fail "launch exited with $launch_status, not 1"
    log_has "launch: the world (pid $world_pid) was killed by signal 9 (Killed): the run cannot go on; stopping every agent" \
      || fail "launch did not say that the world died"
    ! log_has "starting it again" || fail "launch restarted an agent after the world's death"
    check "launch exited 1: $(grep 'launch: the world' "$work/launch.err")"
    no_process_left
    echo "launch_faults.sh: $case_name passed"
    exit 0
    ;;
  refused)
    printf '#!/usr/bin/env bash\necho "refuser: refusing to join" >&2\nexit 2\n' > "$work/refuser"
    chmod +x "$work/refuser"
    started=$(now_ms)
    start_launch --restart on-failure --agent-exe "3=$work/refuser"
    wait_until 20 launch_ended || fail "launch did not end within 20 s of an agent's refusal"
    [ "$launch_status" -eq 1 ] || fail "launch exited with $launch_status, not 1"
    log_has "launch: pursuer 3 ($work/refuser) (pid [0-9]*) exited with status 2 (bad arguments, or it refused to join the world: see its message); stopping the run" \
      || fail "launch did not name the agent that refused"
    ! log_has "starting it again" || fail "launch restarted an agent that exited 2"
    ! log_has "still running 5 s after SIGTERM; killed" \
      || fail "agents outlived launch's SIGTERM (sent while they were still starting): $(grep -c 'after SIGTERM; killed' "$work/launch.err") killed 5 s later"
    check "launch exited 1 after $(( $(now_ms) - started )) ms: $(grep 'launch: pursuer 3' "$work/launch.err")"
    no_process_left
    echo "launch_faults.sh: $case_name passed"
    exit 0
    ;;
  crash_loop)
    printf '#!/usr/bin/env bash\necho "$*" >> "%s/crasher.args"\nexit 1\n' "$work" > "$work/crasher"
    chmod +x "$work/crasher"
    start_launch --restart on-failure:2 --startup-ms 10000 --agent-exe "3=$work/crasher"
    wait_until 40 launch_ended || fail "launch did not end within 40 s"
    [ "$launch_status" -eq 1 ] || fail "launch exited with $launch_status, not 1"
    who="launch: pursuer 3 ($work/crasher) (pid [0-9]*) exited with status 1"
    log_has "$who; starting it again with the same id in 2000 ms (restart 1 of 2)" || fail "no first restart after 2 s"
    log_has "$who; starting it again with the same id in 4000 ms (restart 2 of 2)" || fail "no second restart after 4 s"
    log_has "$who before the run began; the world, which waits for every agent, refuses the run without it at --startup-ms, 10000 ms after its start (--restart on-failure:2 used up)" \
      || fail "no word of the restarts used up before the run began, and of the world's refusal"
    ! log_has "the run goes on without it" || fail "launch said that the run goes on without pursuer 3, which the world never saw"
    [ "$(grep -c "started again" "$work/launch.err")" -eq 2 ] || fail "not started again exactly twice"
    [ "$(wc -l < "$work/crasher.args")" -eq 3 ] || fail "the crasher ran $(wc -l < "$work/crasher.args") times, not 3"
    [ "$(sort -u "$work/crasher.args" | wc -l)" -eq 1 ] || fail "the restarts had other arguments: $(cat "$work/crasher.args")"
    grep -q -- "--role pursuer --id 3 " "$work/crasher.args" || fail "the crasher was not pursuer 3: $(head -n 1 "$work/crasher.args")"
    log_has "launch: the world (pid [0-9]*) exited with status 1: the run cannot go on" || fail "launch did not report the world's refusal"
    check "pursuer 3 ran 3 times with the same arguments, restarts 2 s and 4 s apart, then the world refused the run"
    no_process_left
    echo "launch_faults.sh: $case_name passed"
    exit 0
    ;;
esac

# lost, restart: two pursuers killed at tick >= 5 of episode 1.
if [ "$case_name" = restart ]; then start_launch --restart on-failure; else start_launch; fi
reach_tick_5
set -- $grouped
[ $# -ge 2 ] || set -- 3 7  # in groups if possible, which makes the survivors re-coalesce
victims=("$1" "$2")
declare -A old_pid old_cmdline
for v in "${victims[@]}"; do
  old_pid[$v]="$(pursuer_pid "$v")" || fail "no child of launch plays pursuer $v"
  [ "$(cat "/proc/${old_pid[$v]}/comm")" = pursuit ] || fail "pid ${old_pid[$v]} of pursuer $v is not a pursuit process"
  old_cmdline[$v]="$(cmdline "${old_pid[$v]}")"
done
for v in "${victims[@]}"; do kill -9 "${old_pid[$v]}"; done
echo "killed pursuers ${victims[0]} and ${victims[1]} (pids ${old_pid[${victims[0]}]} and ${old_pid[${victims[1]}]}) at tick $tick of episode $episode"

for v in "${victims[@]}"; do
  wait_until 5 log_has "launch: pursuer $v (pid ${old_pid[$v]}) was killed by signal 9" \
    || fail "launch did not report the death of pursuer $v (pid ${old_pid[$v]}) within 5 s"
  check "$(grep -- "launch: pursuer $v (pid" "$work/launch.err" | head -n 1)"
  wait_until 10 log_has "world: pursuer $v lost" || fail "the world did not declare pursuer $v lost within 10 s"
done
check "the world declared ${victims[*]} lost"
if [ "$case_name" = restart ]; then
  for v in "${victims[@]}"; do
    wait_until 10 log_has "launch: pursuer $v started again (pid" || fail "launch did not start pursuer $v again within 10 s"
    new="$(pursuer_pid "$v")" || fail "no child of launch plays pursuer $v after its restart"
    [ "$new" != "${old_pid[$v]}" ] || fail "pursuer $v has its old pid $new"
    [ "$(cmdline "$new")" = "${old_cmdline[$v]}" ] || fail "pursuer $v restarted as '$(cmdline "$new")', not '${old_cmdline[$v]}'"
    check "pursuer $v started again as pid $new with the same command line"
    wait_until 20 log_has "world: pursuer $v is heard again" || fail "the world did not hear the restarted pursuer $v within 20 s"
  done
  check "the world heard ${victims[*]} again"
fi

started=$(now_ms)
wait_until 70 launch_ended || fail "launch did not end within 70 s (trace: '$(trace_now)')"
[ "$launch_status" -eq 0 ] || fail "launch exited with $launch_status, not 0"
check "launch exited 0, $(( $(now_ms) - started )) ms after the checks above"
no_process_left
if [ "$case_name" = lost ]; then
  ! log_has "started again" || fail "launch restarted an agent without --restart"
  log_has "the run completed; agents died during it: .*pursuer ${victims[0]} was killed by signal 9" || fail "launch's summary does not name the dead agents"
  for v in "${victims[@]}"; do  # the run had begun: the world declares them lost (not: refuses the run)
    log_has "launch: pursuer $v (pid ${old_pid[$v]}) was killed by signal 9 (Killed); the run goes on without it (the world declares it lost after --lease-ms)" \
      || fail "launch did not say that the run goes on without pursuer $v: $(grep -- "launch: pursuer $v (pid" "$work/launch.err")"
  done
fi

python3 - "$work/out/results.json" "$work/out/trace.jsonl" "$case_name" "$episodes" "${victims[@]}" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
trace = [json.loads(l) for l in open(sys.argv[2])]
case, episodes, victims = sys.argv[3], int(sys.argv[4]), sorted(int(v) for v in sys.argv[5:])
def fail(why): sys.exit(f"launch_faults.sh: {case} FAILED: {why}")
if len(r["episodes"]) != episodes:
    fail(f"{len(r['episodes'])} episodes in results.json, not {episodes}")
print(f"  ok: {episodes} episodes played")
def on_grid_at_start(episode, v):
    return any(a[0] == v for t in trace if t["episode"] == episode and t["tick"] == 0 for a in t["agents"])
for v in victims:
    lost = [l for l in r["lost"] if l["agent"] == v]
    if [l["episode"] for l in lost] != [1]:
        fail(f"pursuer {v} should be lost once, in episode 1: lost = {r['lost']}")
    absent = [e["episode"] for e in r["episodes"] if v in e["absent"]]
    present = [e for e in range(1, episodes + 1) if on_grid_at_start(e, v)]
    if case == "lost":
        if absent != list(range(2, episodes + 1)) or present != [1]:
            fail(f"pursuer {v} should be absent from episode 2 on: absent in {absent}, on the grid at the start of {present}")
        print(f"  ok: pursuer {v} lost at tick {lost[0]['tick']} of episode 1, absent from episodes 2-{episodes}")
    else:
        back = min((e for e in present if e > 1), default=None)
        if back is None:
            fail(f"pursuer {v} never back on the grid after its loss: absent in {absent}")
        if absent != list(range(2, back)) or present != [1] + list(range(back, episodes + 1)):
            fail(f"pursuer {v} should be absent until it is back, then present to the end: absent in {absent}, "
                 f"on the grid at the start of {present}")
        print(f"  ok: pursuer {v} lost at tick {lost[0]['tick']} of episode 1, absent in {absent}, "
              f"back from episode {back} to {episodes}")
PY
echo "launch_faults.sh: $case_name passed"
