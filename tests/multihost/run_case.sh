#!/usr/bin/env bash
# Multi-host integration test (ctest label `multihost`): the world on one host of a cluster made of network
# namespaces (scripts/netns-cluster.sh: a bridge, k hosts with their own address, hostname and /dev/shm)
# and the agents spread over the others, each case checked digest by digest against `pursuit sim`.
#
# usage: run_case.sh --exe PURSUIT --case CASE [--other OTHER_PURSUIT] [--episodes N]
# cases: multicast, unicast (multicast dropped by nftables, --peers), discovery_server (Fast DDS; on
#   Cyclone DDS the option must be refused), crowded (12 agents and a viewer behind one address, unicast),
#   container (agents sharing one network namespace, each with its own /dev/shm), shm_pitfall (the same
#   without the UDP-only profile on Fast DDS: the world must refuse the run, naming who cannot hear whom),
#   mixed (odd agents from OTHER), auto_ids (--id auto, the world's seed), auto_ids_split (the same with
#   hosts 2 and 3 cut apart while the agents claim, healed once they all hold one), late_viewer (a fourth host joins
#   after the start and still gets the map; from OTHER when given: a reader of the other vendor),
#   loss_one_P / loss_all_P (P % of the packets host 2 / every host sends dropped; one 150-tick episode),
#   partition (pursuers 0-5 on host 2, 6-9 on host 3, the switch cut between them during episode 2: each
#   side agrees on its own coalition; after the heal the one with the larger view wins and the run ends).
# Exit 77 (ctest: skipped) when the cluster cannot be made here (not root, tools missing).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cluster_sh="$root/scripts/netns-cluster.sh"
exe="" other="" case="" episodes=2
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --other) other="$2"; shift 2 ;;
    --case) case="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    *) echo "run_case.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "run_case.sh: --exe '$exe' is not an executable" >&2; exit 2; }
[ -n "$case" ] || { echo "run_case.sh: --case is required" >&2; exit 2; }
vendor="$("$exe" --version | sed -n 's/.*(\([a-z]*\) .*/\1/p')"
scenario="$root/scenarios/paper.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-mh-$case.XXXXXX")"
name="mh$$"
hosts=3
[ "$case" = late_viewer ] && hosts=4
cleanup() {
  status=$?
  if [ $status -ne 0 ] && [ -f "$work/world.err" ]; then
    echo "--- world stderr (last lines):" >&2; tail -n 25 "$work/world.err" >&2
    for f in "$work"/agent-*.err; do [ -s "$f" ] && { echo "--- $(basename "$f"):" >&2; tail -n 5 "$f" >&2; }; done
  fi
  "$cluster_sh" down "$name" >/dev/null 2>&1 || true
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
rc=0
"$cluster_sh" up "$name" "$hosts" > "$work/cluster.log" 2>&1 || rc=$?
if [ $rc -eq 77 ]; then echo "run_case.sh: $(tail -n 1 "$work/cluster.log"): skipped" >&2; exit 77; fi
[ $rc -eq 0 ] || { cat "$work/cluster.log" >&2; exit 1; }
addr() { "$cluster_sh" addr "$name" "$1"; }
on() { local h=$1; shift; "$cluster_sh" exec "$name" "$h" "$@"; }
a1="$(addr 1)" a2="$(addr 2)" a3="$(addr 3)"

# What each case changes: the network flags, the executable of each agent, the host of each agent.
net=() world_net=() world_net_extra=() seed_args=() sim_seed=() agent_seed_free=0 per_agent_shm=0 expect_refusal=0
agent_host() { if [ "$1" -ge 100 ]; then echo $((2 + ($1 % 2))); else echo $((2 + ($1 % 2))); fi; }
agent_exe() { echo "$exe"; }
profile() { echo "$root/config/$vendor/$1.xml"; }
case "$case" in
  multicast) net=(--dds-profile "$(profile multicast)") ;;
  unicast)
    "$cluster_sh" drop-multicast "$name" all
    net=(--peers "$a1,$a2,$a3") ;;
  discovery_server)
    if [ "$vendor" = cyclonedds ]; then  # Cyclone has none: refused before DDS starts, with the reason
      set +e; out="$(on 1 "$exe" world --scenario "$scenario" --discovery-server "$a1:11811" 2>&1)"; rc=$?; set -e
      echo "$out"
      [ $rc -eq 2 ] && echo "$out" | grep -q "Cyclone DDS has no discovery server" \
        || { echo "a discovery server on Cyclone DDS was not refused with exit 2" >&2; exit 1; }
      echo "run_case.sh: $case passed (refused on $vendor)"; exit 0
    fi
    "$cluster_sh" drop-multicast "$name" all
    on 1 fastdds discovery -i 0 -l "$a1" -p 11811 > "$work/server.log" 2>&1 &
    net=(--discovery-server "$a1:11811") ;;
  crowded)  # 12 agents and a viewer: 13 processes behind host 2's address, unicast discovery only
    "$cluster_sh" drop-multicast "$name" all
    net=(--peers "$a1,$a2")
    # Fast DDS without shared memory, so that the 13 talk through the address's UDP ports, the capacity
    # under test (with shared memory, one of 13 Fast DDS processes once heard none of its local peers while
    # the world heard it over UDP, and the world refused the run; docs/decisions.md).
    [ "$vendor" = fastdds ] && net+=(--dds-profile "$(profile udp-only)")
    agent_host() { echo 2; }
    episodes=4 ;;  # the viewer must be found while the world runs: a Fast DDS participant that misses the
    # first announcements is found at the next, 3 s later (2 episodes take 2-3 s)
  container|shm_pitfall)  # the agents share host 2's network namespace, each with a /dev/shm of its own
    per_agent_shm=1
    agent_host() { echo 2; }
    if [ "$case" = container ]; then
      [ "$vendor" = fastdds ] && net=(--dds-profile "$(profile udp-only)") || net=(--interface eth0)
    else
      expect_refusal=1 net=(--interface eth0)
    fi ;;
  mixed)
    [ -x "$other" ] || { echo "run_case.sh: --other '$other' is not an executable" >&2; exit 2; }
    net=(--interface eth0)
    agent_exe() { if [ $(($1 % 2)) -eq 1 ]; then echo "$other"; else echo "$exe"; fi; } ;;
  auto_ids)  # agents take free ids and the world's seed: nobody tells them either
    net=(--interface eth0) seed_args=(--seed 11) sim_seed=(--seed 11) agent_seed_free=1 ;;
  auto_ids_split)  # the same, hosts 2 and 3 cut apart while the agents claim: each side takes ids the other
    # took too; after the heal the higher nonce of each pair gives its id up and claims another
    net=(--interface eth0) seed_args=(--seed 11) sim_seed=(--seed 11) agent_seed_free=1
    "$cluster_sh" partition "$name" 2 3 ;;
  late_viewer)  # a run long enough (12 episodes paced at 10 ms a tick, ~10 s) that the world still runs when
    # the viewer is discovered: a Fast DDS participant that misses the first announcements is seen at the
    # next, 3 s later, and the history of a writer that has ended is gone with it (unpaced, 12 episodes
    # took 1.8 s once the pursuers learned faster)
    net=(--interface eth0) episodes=12 world_net_extra=(--min-tick-ms 10) ;;
  loss_one_*|loss_all_*)  # every lost sample stalls the lockstep until a heartbeat repairs it: 150 ticks
    percent="${case##*_}" where=2
    [ "${case#loss_all}" != "$case" ] && where=all
    "$cluster_sh" loss "$name" "$where" "$percent"
    sed 's/max_ticks: 1000/max_ticks: 150/' "$scenario" > "$work/paper150.yaml"
    grep -q "max_ticks: 150" "$work/paper150.yaml" || { echo "run_case.sh: cannot shorten $scenario" >&2; exit 1; }
    scenario="$work/paper150.yaml" episodes=1
    # The case asks that no sample is lost for good; the world's 2 s intent deadline is a liveness policy,
    # and at 30 % loss on a loaded 2-core machine a repair that is itself lost twice can outlast it (the
    # intent then counts as stay, the world says so, and the digest leaves sim's): 10 s here.
    net=(--interface eth0) world_net_extra=(--intent-timeout-ms 10000) ;;
  partition)  # the world (and the evaders) on host 1 reach both sides; a paced world (12.5 ticks/s, 60-tick
    # episodes) keeps the partition short (DDS's own participant leases stay whole) and leaves time to look
    sed 's/max_ticks: 1000/max_ticks: 60/' "$scenario" > "$work/paper60.yaml"
    grep -q "max_ticks: 60" "$work/paper60.yaml" || { echo "run_case.sh: cannot shorten $scenario" >&2; exit 1; }
    scenario="$work/paper60.yaml" episodes=3
    # (At 25 ticks/s the epoch of episode 2 ended by a capture 2.2 s in, before the healed sides had
    # rediscovered each other, once pursuers learnt from each other's moves and caught sooner.)
    net=(--interface eth0) world_net_extra=(--min-tick-ms 80)
    agent_host() { if [ "$1" -ge 100 ]; then echo 1; elif [ "$1" -le 5 ]; then echo 2; else echo 3; fi; } ;;
  *) echo "run_case.sh: unknown case '$case'" >&2; exit 2 ;;
esac
world_net=("${net[@]}" "${world_net_extra[@]}")

"$exe" sim --scenario "$scenario" --episodes "$episodes" "${sim_seed[@]}" --out "$work/sim" > /dev/null

started=$(date +%s.%N)
startup_ms=60000
[ $expect_refusal -eq 1 ] && startup_ms=8000
on 1 "$exe" --log-level info world --scenario "$scenario" --episodes "$episodes" "${seed_args[@]}" --out "$work/dds" \
  --startup-ms "$startup_ms" "${world_net[@]}" > "$work/world.out" 2> "$work/world.err" &
world_pid=$!
pids=() names=()  # names[i]: what pids[i] is, for the reports
start_agent() {  # start_agent ROLE ID
  local role=$1 id=$2 h idarg=$2
  h="$(agent_host "$id")"
  [ $agent_seed_free -eq 1 ] && idarg=auto
  if [ $per_agent_shm -eq 1 ]; then
    "$cluster_sh" exec-private-shm "$name" "$h" "$(agent_exe "$id")" agent --role "$role" --id "$idarg" \
      --scenario "$scenario" "${net[@]}" > /dev/null 2> "$work/agent-$role-$id.err" &
  else
    on "$h" "$(agent_exe "$id")" --log-level info agent --role "$role" --id "$idarg" --scenario "$scenario" \
      "${net[@]}" > /dev/null 2> "$work/agent-$role-$id.err" &
  fi
  pids+=($!) names+=("$role $id (agent-$role-$id.err)")
}
if [ "$case" = crowded ]; then  # the thirteenth process behind host 2's address, started first: its discovery
  # overlaps the agents' start-up, and a two-episode run is over in 2-3 s
  on 2 "$exe" view --once --timeout 60 "${net[@]}" > "$work/crowded-view.out" 2>&1 &
  pids+=($!) names+=("the viewer (crowded-view.out)")
fi
for id in 0 1 2 3 4 5 6 7 8 9; do start_agent pursuer "$id"; done
for id in 100 101; do start_agent evader "$id"; done
if [ "$case" = auto_ids_split ]; then  # heal once every agent holds an id
  claimed_all() { [ "$(cat "$work"/agent-*.err | grep -c "this process is")" -ge 12 ]; }
  for _ in $(seq 1 600); do claimed_all && break; sleep 0.1; done
  claimed_all || { echo "run_case.sh: the agents did not all claim an id within 60 s" >&2; exit 1; }
  echo "claimed during the partition: $(cat "$work"/agent-*.err | sed -n 's/.*this process is \([a-z]* [0-9]*\)$/\1/p' \
    | sort | uniq -c | awk '$1 > 1 {print $2, $3}' | tr '\n' ' ')twice"
  "$cluster_sh" heal "$name"
fi

# The watchdog: every wait below has a deadline; ctest's TIMEOUT is the last resort.
wait_for() {  # wait_for SECONDS PID: 0 when PID ended in time (its status in $ended), 1 otherwise
  local deadline=$(( $(date +%s) + $1 )) pid=$2
  while kill -0 "$pid" 2>/dev/null; do
    [ "$(date +%s)" -lt $deadline ] || return 1
    sleep 0.2
  done
  set +e; wait "$pid"; ended=$?; set -e
  return 0
}
stuck() {  # stuck I: say which process outlived its deadline and where its threads are
  local pid=${pids[$1]} child
  echo "run_case.sh: ${names[$1]} (pid $pid) is still running; its threads:" >&2
  # the launcher's child runs in the host's namespace; its stack says where it waits
  for child in $(pgrep -P "$pid" 2>/dev/null) $pid; do
    timeout 20 gdb -batch -p "$child" -ex "thread apply all bt 8" 2>/dev/null | grep -E "^(Thread|#)" | head -n 60 >&2 || true
  done
  [ -s "$work/crowded-view.out" ] && { echo "--- crowded-view.out:" >&2; head -n 5 "$work/crowded-view.out" >&2; }
  return 0
}
if [ "$case" = late_viewer ]; then  # join once the first episode runs, expect the map all the same
  for _ in $(seq 1 300); do grep -q "episode 1 begins" "$work/world.err" && break; sleep 0.1; done
  grep -q "episode 1 begins" "$work/world.err" || { echo "the run did not begin" >&2; exit 1; }
  joined_at=$(date +%s)
  viewer="${other:-$exe}"  # with --other: a reader of the other vendor joins a history it must still get
  set +e; view_out="$(timeout 60 "$cluster_sh" exec "$name" 4 "$viewer" view --once --timeout 30 "${net[@]}")"; set -e
  echo "late viewer on host 4 ($("$viewer" --version)): $view_out" | head -n 2
  if [ "$(echo "$view_out" | sed -n 1p)" != "map 80x80 scenario 'paper' obstacles 340" ]; then
    kill -0 $world_pid 2>/dev/null && still="still running" || still="already ended"
    echo "the late viewer did not get the map within 30 s (the world has $still)" >&2; exit 1
  fi
  echo "the late viewer got the map $(( $(date +%s) - joined_at )) s after the run began"
fi
if [ "$case" = partition ]; then
  # commits EPOCH ID...: the view size of each pursuer's latest commit of EPOCH (from its log), "-" if none
  commits() {
    local e=$1 id; shift
    for id in "$@"; do
      sed -n "s/.*committed epoch $e round [0-9]* (view of \([0-9]*\)).*/\1/p" "$work/agent-pursuer-$id.err" | tail -n 1 | grep . || echo -
    done | tr '\n' ' '
  }
  until_true() {  # until_true SECONDS WHAT CMD...: poll CMD every 0.1 s
    local deadline=$(( $(date +%s) + $1 )) what=$2; shift 2
    until "$@"; do
      [ "$(date +%s)" -lt $deadline ] || { echo "run_case.sh: $what did not happen within the deadline" >&2; exit 1; }
      sleep 0.1
    done
  }
  until_true 60 "episode 1" grep -q "episode 1 begins" "$work/world.err"
  "$cluster_sh" partition "$name" 2 3
  echo "partition: hosts 2 (pursuers 0-5) and 3 (pursuers 6-9) cut apart during episode 1"
  until_true 120 "episode 2" grep -q "episode 2 begins" "$work/world.err"
  epoch="$(sed -n 's/.*episode 2 begins (task epoch \([0-9]*\)).*/\1/p' "$work/world.err" | head -n 1)"
  sides_decided() { [ "$(commits "$epoch" 0 1 2 3 4 5)" = "6 6 6 6 6 6 " ] && [ "$(commits "$epoch" 6 7 8 9)" = "4 4 4 4 " ]; }
  until_true 30 "each side's coalition of epoch $epoch" sides_decided
  echo "epoch $epoch during the partition: views of host 2's pursuers $(commits "$epoch" 0 1 2 3 4 5)| host 3's $(commits "$epoch" 6 7 8 9)"
  "$cluster_sh" heal "$name"
  healed() { [ "$(commits "$epoch" 0 1 2 3 4 5 6 7 8 9)" = "6 6 6 6 6 6 6 6 6 6 " ]; }
  until_true 30 "adoption of the larger view after the heal" healed
  echo "after the heal: views $(commits "$epoch" 0 1 2 3 4 5 6 7 8 9)(host 3's pursuers adopted host 2's coalition)"
fi
wait_for 360 $world_pid || { echo "run_case.sh: the world did not end within 360 s" >&2; exit 1; }
world_status=$ended
wall=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$started" "$(date +%s.%N)")
if [ $expect_refusal -eq 1 ]; then
  [ "$world_status" -ne 0 ] || { echo "the world started a run whose agents cannot hear each other" >&2; exit 1; }
  grep -q "refusing to start the run" "$work/world.err" || { echo "no refusal message" >&2; exit 1; }
  # The refusal must be for the reason under test: every agent reached the world, the pursuers do not hear
  # each other (not agents that never started).
  grep "does not hear pursuer" "$work/world.err" | head -n 4
  grep -q "does not hear pursuer" "$work/world.err" || { echo "the refusal names no deaf pursuer" >&2; exit 1; }
  if grep -E "hears nothing from it|not heard for" "$work/world.err"; then
    echo "an agent never reached the world: not the case under test" >&2; exit 1
  fi
  agents_deadline=$(( $(date +%s) + 30 ))
  for i in "${!pids[@]}"; do wait_for $(( agents_deadline - $(date +%s) )) "${pids[$i]}" \
      || { stuck "$i"; echo "${names[$i]} outlived the refused run by 30 s" >&2; exit 1; }
    [ "$ended" -ne 0 ] || { echo "an agent exited 0 from a refused run" >&2; exit 1; }; done
  echo "run_case.sh: $case passed: the world refused the run (exit $world_status) in $wall s"
  exit 0
fi
[ "$world_status" -eq 0 ] || { echo "run_case.sh: the world exited with $world_status" >&2; exit 1; }
agents_deadline=$(( $(date +%s) + 30 ))  # one deadline for all: the whole case stays within ctest's TIMEOUT
for i in "${!pids[@]}"; do
  wait_for $(( agents_deadline - $(date +%s) )) "${pids[$i]}" \
    || { stuck "$i"; echo "run_case.sh: ${names[$i]} did not end within 30 s of the world" >&2; exit 1; }
  [ "$ended" -eq 0 ] || { echo "run_case.sh: ${names[$i]} exited with $ended" >&2; exit 1; }
done
[ "$case" = crowded ] && { head -n 1 "$work/crowded-view.out"; grep -q "^map 80x80" "$work/crowded-view.out" \
  || { echo "the viewer behind the crowded address got no map" >&2; exit 1; }; }
if [ $agent_seed_free -eq 1 ]; then
  # the last id each process took (one that gave its id up says so and claims another)
  ids="$(for f in "$work"/agent-*.err; do sed -n 's/.*this process is \([a-z]* [0-9]*\)$/\1/p' "$f" | tail -n 1; done \
    | sort | tr '\n' ' ')"
  echo "claimed: $ids"
  echo "claimed again after giving an id up: $(cat "$work"/agent-*.err | grep -c "claiming another id") processes"
  if [ "$case" = auto_ids_split ] && ! grep -q "claiming another id" "$work"/agent-*.err; then
    echo "run_case.sh: no process gave an id up after the heal: the partition did not split the claims" >&2; exit 1
  fi
  [ "$ids" = "evader 100 evader 101 pursuer 0 pursuer 1 pursuer 2 pursuer 3 pursuer 4 pursuer 5 pursuer 6 pursuer 7 pursuer 8 pursuer 9 " ] \
    || { echo "the agents did not claim every id exactly once" >&2; exit 1; }
fi
if [ "$case" = partition ]; then  # the partition changes the trajectory: no digest to compare
  echo "run_case.sh: $case passed on $vendor in $wall s wall"; exit 0
fi
python3 - "$work/sim/results.json" "$work/dds/results.json" <<'PY'
import json, sys
sim, dds = (json.load(open(p)) for p in sys.argv[1:3])
a = [e["digest"] for e in sim["episodes"]]
b = [e["digest"] for e in dds["episodes"]]
print("sim digests:", a, " cluster digests:", b)
if a != b:
    sys.exit("trajectory digests differ between pursuit sim and the cluster run")
if min(e["rounds"] for e in dds["epochs"]) < 1:
    sys.exit("an epoch without a commit seen by the world")
PY
echo "run_case.sh: $case passed on $vendor in $wall s wall"
