#!/usr/bin/env bash
# The scale scenario over DDS across hosts: SIZE×SIZE grid, 100 pursuers and 25 evaders
# (bench/scale_scenario.py), the world on host 1 of a 3-host cluster of network namespaces
# (scripts/netns-cluster.sh) and one process per agent spread over hosts 2 and 3, for each vendor; then
# `pursuit sim` on the same scenario, episode by episode digest against digest (a mismatch fails the
# script). Measured in the same run: the start-up (from the first process started to the world's first
# state of episode 1, by the world's log), the agreement's median latency (results.json epochs), the
# median wall time of a lockstep tick (the world's trace.jsonl watched as it grows: the time between two
# consecutive lines, ticks that begin a task epoch, and so include an agreement, left out), the median
# `ddsperf ping`/`pong` round trip between hosts 2 and 3 (taken just before each vendor's run, on the idle
# cluster) and the tick and the agreement in round trips. Prints a Markdown table on stdout.
#
# usage: bench/scale_dds.sh   (root, after building build/fastdds and build/cyclonedds)
#   SIZE=256          grid side (SIZE×SIZE)           EPISODES=1       episodes per run
#   VENDORS="fastdds cyclonedds"  also: mixed (world and even-indexed agents Fast DDS, the others Cyclone)
#   PURSUERS=100 EVADERS=25       DISCOVERY=multicast | unicast (--peers, multicast dropped at the switch)
#   FASTDDS_PROFILE=udp-only  CYCLONEDDS_PROFILE=multicast   config/VENDOR/NAME.xml of every process. Fast
#     DDS without shared memory: with ~63 processes a host on 2 loaded cores, Fast DDS 2.9.1's shared-memory
#     transport aborted agents ("Interprocess mutex timeout when locking"); both profiles fit any number of
#     processes a host (Fast DDS mutation_tries 127, Cyclone ParticipantIndex none).
#   STARTUP_S=900     deadline for episode 1 to begin  RUN_S=3600  deadline for the run once begun
#   LEASE_MS=10000    the agents' and the world's lease (the default 1 s loses starved agents at this load)
#   DDSPERF_S=10      length of the ddsperf ping       KEEP=1      keep the work folder (its path on stderr)
# Every wait has a deadline; on a stall the script says what it saw and exits 1. The cluster and every
# process it started are removed on exit.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cluster_sh="$root/scripts/netns-cluster.sh"
size="${SIZE:-256}" episodes="${EPISODES:-1}" vendors="${VENDORS:-fastdds cyclonedds}"
pursuers="${PURSUERS:-100}" evaders="${EVADERS:-25}" discovery="${DISCOVERY:-multicast}"
startup_s="${STARTUP_S:-900}" run_s="${RUN_S:-3600}" lease_ms="${LEASE_MS:-10000}" ddsperf_s="${DDSPERF_S:-10}"

die_usage() { echo "scale_dds.sh: $*" >&2; exit 2; }
for var in size episodes pursuers evaders startup_s run_s lease_ms ddsperf_s; do
  [[ "${!var}" =~ ^[1-9][0-9]*$ ]] || die_usage "${var^^}='${!var}' is not a positive integer"
done
[ "$lease_ms" -ge 20 ] && [ "$lease_ms" -le 600000 ] || die_usage "LEASE_MS=$lease_ms is not in 20..600000"
[ "$size" -ge 2 ] && [ "$size" -le 4096 ] || die_usage "SIZE=$size is not in 2..4096"
[[ "$discovery" =~ ^(multicast|unicast)$ ]] || die_usage "DISCOVERY='$discovery': multicast or unicast"
declare -A profiles=([fastdds]="${FASTDDS_PROFILE:-udp-only}" [cyclonedds]="${CYCLONEDDS_PROFILE:-multicast}")
for b in fastdds cyclonedds; do
  [ -f "$root/config/$b/${profiles[$b]}.xml" ] || die_usage "no profile config/$b/${profiles[$b]}.xml"
done
for v in $vendors; do
  [[ "$v" =~ ^(fastdds|cyclonedds|mixed)$ ]] || die_usage "VENDORS: '$v' is not fastdds, cyclonedds or mixed"
  for b in fastdds cyclonedds; do
    [ "$v" = mixed ] || [ "$v" = "$b" ] || continue
    [ -x "$root/build/$b/cli/pursuit" ] || die_usage "no $root/build/$b/cli/pursuit (build the $b tree first)"
  done
done
[ "$(id -u)" -eq 0 ] || { echo "scale_dds.sh: needs root (network namespaces)" >&2; exit 2; }
command -v ddsperf > /dev/null || { echo "scale_dds.sh: no ddsperf (cyclonedds-tools)" >&2; exit 2; }

name="sd$$"
work="$(mktemp -d /tmp/pursuit-scale-dds.XXXXXX)"
started_pids=()  # every process this script started, stopped by pid on exit
cleanup() {
  local status=$? pid
  trap - EXIT INT TERM
  for pid in "${started_pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${started_pids[@]}"; do timeout 10 tail --pid="$pid" -f /dev/null 2>/dev/null || kill -KILL "$pid" 2>/dev/null || true; done
  "$cluster_sh" down "$name" > /dev/null 2>&1 || true
  if [ "${KEEP:-0}" = 1 ] || [ $status -ne 0 ]; then echo "scale_dds.sh: logs kept in $work" >&2; else rm -rf "$work"; fi
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
rc=0
"$cluster_sh" up "$name" 3 > "$work/cluster.log" 2>&1 || rc=$?
[ $rc -eq 0 ] || { cat "$work/cluster.log" >&2; exit 1; }
# on I CMD...: CMD on host I, by nsenter into its holder (as "netns-cluster.sh exec" does, without a bash
# per process: 125 of them at once took minutes on 2 cores); execs in place, so $! is CMD's own pid.
holders=("" "$("$cluster_sh" pid "$name" 1)" "$("$cluster_sh" pid "$name" 2)" "$("$cluster_sh" pid "$name" 3)")
on() { local h=$1; shift; nsenter -t "${holders[$h]}" -m -u -n --wd="$PWD" -- "$@"; }
a1="$("$cluster_sh" addr "$name" 1)" a2="$("$cluster_sh" addr "$name" 2)" a3="$("$cluster_sh" addr "$name" 3)"
[ "$discovery" = unicast ] && "$cluster_sh" drop-multicast "$name" all
start_bg() {  # start_bg LOG [on I] CMD...: CMD in the background (on host I), its pid in $last_pid and
  local log=$1 h  # recorded for the cleanup; "on" expanded here, as a function would run in a subshell
  shift
  if [ "$1" = on ]; then h=$2; shift 2; set -- nsenter -t "${holders[$h]}" -m -u -n --wd="$PWD" -- "$@"; fi
  "$@" > "$log" 2>&1 < /dev/null &
  last_pid=$!
  started_pids+=("$last_pid")
}

scenario="$work/scale-$size.yaml"
python3 "$root/bench/scale_scenario.py" --width "$size" --height "$size" --pursuers "$pursuers" \
  --evaders "$evaders" --planner shortest --out "$scenario"
ids="$(python3 -c "import yaml,sys; s=yaml.safe_load(open(sys.argv[1])); print(' '.join(
  [f'pursuer:{p[\"id\"]}' for p in s['pursuers']] + [f'evader:{e[\"id\"]}' for e in s['evaders']]))" "$scenario")"

# The watcher: each line of the world's trace as it is written (monotonic time, episode, tick, task
# epoch), and the memory and threads of the run's processes once a second (peaks in the last line).
cat > "$work/watch.py" <<'PY'
import json, os, signal, sys, time
trace, pids_file, out = sys.argv[1:4]
f = open(out, "w", buffering=1)
peak = {"rss_kb": 0, "threads": 0, "agent_rss_kb": 0}
signal.signal(signal.SIGTERM, lambda *_: (f.write(json.dumps({"peak": peak}) + "\n"), sys.exit(0)))
def sample():
    rss = threads = procs = agent_max = 0
    for pid in open(pids_file).read().split():
        try:
            st = dict(l.split(":", 1) for l in open(f"/proc/{pid}/status") if ":" in l)
        except OSError:
            continue
        kb, n = int(st.get("VmRSS", "0 kB").split()[0]), int(st["Threads"])
        rss, threads, procs = rss + kb, threads + n, procs + 1
        if "agent" in open(f"/proc/{pid}/cmdline").read():
            agent_max = max(agent_max, kb)
    peak.update(rss_kb=max(peak["rss_kb"], rss), threads=max(peak["threads"], threads),
                agent_rss_kb=max(peak["agent_rss_kb"], agent_max))
    f.write(json.dumps({"t": time.monotonic(), "procs": procs, "rss_kb": rss, "threads": threads,
                        "load": os.getloadavg()[0]}) + "\n")
src, buf, next_sample = None, "", 0.0
while True:
    now = time.monotonic()
    if now >= next_sample:
        sample(); next_sample = now + 1.0
    if src is None and os.path.exists(trace):
        src = open(trace)
    chunk = src.read() if src else ""
    if chunk:
        now = time.monotonic(); buf += chunk
        *lines, buf = buf.split("\n")
        for line in lines:
            r = json.loads(line)
            f.write(json.dumps({"tick_t": now, "episode": r["episode"], "tick": r["tick"],
                                "epoch": r["task_epoch"]}) + "\n")
    else:
        time.sleep(0.001)
PY

# rtt VENDOR: the median of ddsperf ping's per-second medians (µs), ping on host 2, pong on host 3.
rtt() {
  local f="$work/ping-$1.txt" pong
  local uri=""  # without multicast, ddsperf (Cyclone) finds its peer through the two hosts' addresses
  [ "$discovery" = unicast ] && uri="<General><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"$a2\"/><Peer address=\"$a3\"/></Peers></Discovery>"
  start_bg "$work/pong-$1.txt" on 3 env CYCLONEDDS_URI="$uri" timeout $((ddsperf_s + 30)) ddsperf -i 7 -D $((ddsperf_s + 15)) pong
  pong=$last_pid
  CYCLONEDDS_URI="$uri" timeout $((ddsperf_s + 25)) "$cluster_sh" exec "$name" 2 ddsperf -i 7 -D "$ddsperf_s" -Qminmatch:1 -Qinitwait:10 ping \
    > "$f" 2>&1 || { echo "scale_dds.sh: ddsperf ping between hosts 2 and 3 failed:" >&2; tail -n 3 "$f" >&2; exit 1; }
  kill -TERM "$pong" 2>/dev/null || true
  timeout 10 tail --pid="$pong" -f /dev/null || kill -KILL "$pong" 2>/dev/null || true
  python3 - "$f" <<'PY'
import re, statistics, sys
vals = [float(v) for v in re.findall(r"50%\s+([0-9.]+)us", open(sys.argv[1]).read())]
if not vals:
    sys.exit("scale_dds.sh: ddsperf printed no round trip")
print(statistics.median(vals))
PY
}

# The network options of a process of each vendor; vendor_of RUN INDEX sets $vendor to that of agent INDEX
# (the world: -1). No subshell per process: 125 forks of $(...) on a loaded machine took a minute.
declare -A net_for
for b in fastdds cyclonedds; do
  net_for[$b]="--dds-profile $root/config/$b/${profiles[$b]}.xml"
  [ "$discovery" = unicast ] && net_for[$b]+=" --peers $a1,$a2,$a3"
done
vendor_of() {
  vendor=$1
  if [ "$1" = mixed ]; then vendor=fastdds; [ "$2" -ge 0 ] && [ $(($2 % 2)) -eq 1 ] && vendor=cyclonedds; fi
  return 0
}

stall() {  # stall RUN WHAT: what was seen when a deadline passed; then exit 1
  local dir="$work/$1" alive=0 pid
  echo "scale_dds.sh: STALL on $1: $2" >&2
  echo "--- world (last lines of world.err):" >&2; tail -n 8 "$dir/world.err" >&2 || true
  for pid in $(cat "$dir/pids"); do [ -e "/proc/$pid" ] && alive=$((alive + 1)); done
  echo "--- processes of the run still alive: $alive of $(wc -w < "$dir/pids")" >&2
  echo "--- trace lines: $(grep -c tick_t "$dir/watch.jsonl" || true); last: $(grep tick_t "$dir/watch.jsonl" | tail -n 1)" >&2
  echo "--- last sample: $(grep '"procs"' "$dir/watch.jsonl" | tail -n 1)" >&2
  echo "--- agents with warnings or errors: $(grep -l -E '\[(warning|error)\]' "$dir"/agent-*.err 2>/dev/null | wc -l);" \
    "e.g.: $(grep -h -E '\[(warning|error)\]' "$dir"/agent-*.err 2>/dev/null | head -n 3)" >&2
  exit 1
}
wait_until() {  # wait_until SECONDS RUN WHAT CMD...: poll CMD every 0.5 s until true, or stall
  local secs=$1 deadline=$(( $(date +%s) + $1 )) run=$2 what=$3; shift 3
  until "$@"; do
    [ "$(date +%s)" -lt $deadline ] || stall "$run" "$what did not happen within $secs s"
    sleep 0.5
  done
}
gone() { ! kill -0 "$1" 2>/dev/null; }
begun() { grep -q "world: episode 1 begins" "$1"; }
all_gone() { local p; for p in $(cat "$1"); do kill -0 "$p" 2>/dev/null && return 1; done; return 0; }

# run RUN: the world on host 1, agent i on host 2 + i % 2, to the end of the run; then its sim
run() {
  local r=$1 dir="$work/$1" world_exe i=0 h spec watcher world vendor
  mkdir -p "$dir"; : > "$dir/pids"
  vendor_of "$r" -1; world_exe="$root/build/$vendor/cli/pursuit"
  start_bg "$dir/watch.out" python3 "$work/watch.py" "$dir/dds/trace.jsonl.tmp" "$dir/pids" "$dir/watch.jsonl"
  watcher=$last_pid
  date +%s.%N > "$dir/t0"  # the first process of the run
  # shellcheck disable=SC2086
  start_bg "$dir/world.err" on 1 "$world_exe" --log-level info world --scenario "$scenario" --episodes "$episodes" \
    --out "$dir/dds" --startup-ms $((startup_s * 1000)) --intent-timeout-ms 600000 --lease-ms "$lease_ms" \
    --quiet ${net_for[$vendor]}
  world=$last_pid; echo "$world" >> "$dir/pids"
  for spec in $ids; do
    h=$((2 + i % 2)); vendor_of "$r" "$i"
    # shellcheck disable=SC2086
    start_bg "$dir/agent-${spec%%:*}-${spec##*:}.err" on "$h" "$root/build/$vendor/cli/pursuit" --log-level info \
      agent --role "${spec%%:*}" --id "${spec##*:}" --scenario "$scenario" --startup-ms $((startup_s * 1000)) \
      --world-timeout-ms 600000 --lease-ms "$lease_ms" ${net_for[$vendor]}
    echo "$last_pid" >> "$dir/pids"; i=$((i + 1))
  done
  date +%s.%N > "$dir/t_started"
  wait_until $((startup_s + 60)) "$r" "episode 1 begins (world log)" begun_or_gone "$dir/world.err" "$world"
  begun "$dir/world.err" || stall "$r" "the world ended before episode 1 began"
  wait_until "$run_s" "$r" "the end of the run (world exit)" gone "$world"
  set +e; wait "$world"; local ws=$?; set -e
  [ $ws -eq 0 ] || stall "$r" "the world exited with status $ws"
  wait_until 120 "$r" "every agent's exit within 120 s of the world's" all_gone "$dir/pids"
  local pid failed=0 st
  for pid in $(tail -n +2 "$dir/pids"); do set +e; wait "$pid"; st=$?; set -e; [ $st -eq 0 ] || failed=$((failed + 1)); done
  echo "$failed" > "$dir/agents_failed"
  kill -TERM "$watcher" 2>/dev/null || true
  timeout 10 tail --pid="$watcher" -f /dev/null || true
  "$world_exe" sim --scenario "$scenario" --episodes "$episodes" --out "$dir/sim" > /dev/null
}
begun_or_gone() { begun "$1" || gone "$2"; }

# row RUN RTT_US: one JSON line of the run's figures (and whether its digests are sim's)
row() {
  python3 - "$work/$1" "$1" "$2" <<'PY'
import datetime, json, re, statistics, sys
d, run, rtt_us = sys.argv[1], sys.argv[2], float(sys.argv[3])
med = statistics.median
t0 = float(open(f"{d}/t0").read())
def logged(pattern):  # the epoch time of the world's first log line matching pattern ([%H:%M:%S.%e] ...)
    for line in open(f"{d}/world.err"):
        m = re.match(r"\[(\d+):(\d+):(\d+)\.(\d+)\]", line)
        if m and re.search(pattern, line):
            base = datetime.datetime.fromtimestamp(t0)
            at = base.replace(hour=int(m[1]), minute=int(m[2]), second=int(m[3]), microsecond=int(m[4]) * 1000)
            if at < base - datetime.timedelta(hours=12):
                at += datetime.timedelta(days=1)
            return at.timestamp()
    return None
res, sim = (json.load(open(f"{d}/{k}/results.json")) for k in ("dds", "sim"))
epochs = res["epochs"]
later = epochs[1:] or epochs
watch = [json.loads(l) for l in open(f"{d}/watch.jsonl")]
ticks = [w for w in watch if "tick_t" in w]
gaps = [(b["tick_t"] - a["tick_t"]) * 1e3 for a, b in zip(ticks, ticks[1:])
        if a["episode"] == b["episode"] and a["epoch"] == b["epoch"] and b["tick"] == a["tick"] + 1]
peak = next((w["peak"] for w in watch if "peak" in w), {})
by_ep = {}
for e in epochs:
    by_ep[e["episode"]] = by_ep.get(e["episode"], 0) + e["agreement_us"]
excl = [(e["wall_us"] - by_ep.get(e["episode"], 0)) / 1e3 / max(1, e["ticks"] - sum(1 for x in epochs if x["episode"] == e["episode"]))
        for e in res["episodes"]]
missing = re.search(r"(\d+) intents missed their deadline", open(f"{d}/world.err").read())
tick_ms = med(gaps) if gaps else float("nan")
agree_ms = med(x["agreement_us"] for x in later) / 1e3
print(json.dumps({
    "run": run, "startup_s": (logged(r"world: episode 1 begins") or float("nan")) - t0,
    "present_s": (logged(r"world: all \d+ agents present") or float("nan")) - t0,
    "launched_s": float(open(f"{d}/t_started").read()) - t0,
    "epochs": len(epochs), "agree_ms": agree_ms, "first_agree_ms": epochs[0]["agreement_us"] / 1e3,
    "rounds_max": max(x["rounds"] for x in epochs), "deliveries": med(x.get("deliveries", 0) for x in later),
    "tick_ms": tick_ms, "tick_n": len(gaps), "tick_p90_ms": sorted(gaps)[int(0.9 * (len(gaps) - 1))] if gaps else float("nan"),
    "tick_excl_ms": med(excl),
    "ticks": sum(e["ticks"] for e in res["episodes"]),
    "ticks_per_s": sum(e["ticks"] for e in res["episodes"]) / (sum(e["wall_us"] for e in res["episodes"]) / 1e6),
    "rtt_us": rtt_us, "tick_rtt": tick_ms * 1e3 / rtt_us, "agree_rtt": agree_ms * 1e3 / rtt_us,
    "dds_digests": [e["digest"] for e in res["episodes"]], "sim_digests": [e["digest"] for e in sim["episodes"]],
    "lost": len(res.get("lost", [])), "missing_intents": int(missing[1]) if missing else 0,
    "agents_failed": int(open(f"{d}/agents_failed").read()),
    "peak_rss_mib": peak.get("rss_kb", 0) / 1024, "peak_agent_rss_mib": peak.get("agent_rss_kb", 0) / 1024,
    "peak_threads": peak.get("threads", 0)}))
PY
}

table() {  # table ROWS: the Markdown table of the runs
  python3 - "$1" "$size" "$pursuers" "$evaders" "$episodes" "$discovery" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
size, p, e, n, disc = sys.argv[2:7]
names = {"fastdds": "Fast DDS 2.9.1", "cyclonedds": "Cyclone DDS 0.10.2", "mixed": "mixed (world + even agents Fast DDS)"}
print(f"{size}×{size} grid, {p} pursuers + {e} evaders (one process each, hosts 2 and 3), world on host 1, "
      f"{n} episode(s), {disc} discovery")
print()
print("| vendor | start-up | agreement median (epochs 2..) | first epoch | rounds max | tick median | tick p90 "
      "| ticks/s | ddsperf RTT 2↔3 | tick in RTT | agreement in RTT | digests = sim | lost / missed intents "
      "| peak RSS (all) / agent max | peak threads |")
print("|" + "---|" * 15)
for r in rows:
    same = "yes" if r["dds_digests"] == r["sim_digests"] else "**NO**"
    print(f"| {names[r['run']]} | {r['startup_s']:.1f} s (all present {r['present_s']:.1f} s, launched {r['launched_s']:.1f} s) "
          f"| {r['agree_ms']:.0f} ms ({r['epochs']} epochs, {r['deliveries']:.0f} deliveries) | {r['first_agree_ms']:.0f} ms "
          f"| {r['rounds_max']} | {r['tick_ms']:.2f} ms ({r['tick_n']} ticks; results.json: {r['tick_excl_ms']:.2f}) "
          f"| {r['tick_p90_ms']:.2f} ms | {r['ticks_per_s']:.1f} | {r['rtt_us']:.1f} µs | {r['tick_rtt']:.0f} "
          f"| {r['agree_rtt']:.0f} | {same} | {r['lost']} / {r['missing_intents']} "
          f"| {r['peak_rss_mib']:.0f} MiB / {r['peak_agent_rss_mib']:.0f} MiB | {r['peak_threads']} |")
PY
}

rows="$work/rows.jsonl"; : > "$rows"
for v in $vendors; do
  echo "scale_dds.sh: $v: ddsperf between hosts 2 and 3, then the run ($pursuers + $evaders agents, ${size}x$size)" >&2
  rtt_us="$(rtt "$v")"
  run "$v"
  row "$v" "$rtt_us" >> "$rows"
  python3 -c "import json,sys; r=json.loads(open(sys.argv[1]).readlines()[-1]); print('scale_dds.sh:', r['run'], 'start-up', round(r['startup_s'],1), 's, tick', round(r['tick_ms'],2), 'ms, digests', r['dds_digests'], 'sim', r['sim_digests'])" "$rows" >&2
done
table "$rows"
python3 - "$rows" <<'PY'
import json, sys
bad = [r for r in map(json.loads, open(sys.argv[1])) if r["dds_digests"] != r["sim_digests"]]
for r in bad:
    print(f"scale_dds.sh: {r['run']}: the DDS run's digests {r['dds_digests']} differ from sim's {r['sim_digests']}",
          file=sys.stderr)
incomplete = [r for r in map(json.loads, open(sys.argv[1])) if r["lost"] or r["agents_failed"]]
for r in incomplete:
    print(f"scale_dds.sh: {r['run']}: {r['lost']} agent(s) lost, {r['agents_failed']} exited non-zero", file=sys.stderr)
sys.exit(1 if bad or incomplete else 0)
PY
