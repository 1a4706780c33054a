#!/usr/bin/env bash
# `pursuit record` on a 2-episode `launch` run in a private network namespace (tests/integration/harness.sh),
# started before the run, which waits for it (launch --observers 1: the world counts it once DDS matched it):
# it ends with the run (exit 0) and its file, read by Foxglove's own libraries
# (tests/browser/mcap_check.js: McapIndexedReader and McapStreamReader, the omgidl schema it carries), has
# the 11 channels with their schemas, and a world state for every tick of trace.jsonl, each equal to the
# trace's line (tests/view/state_poll.py); `replay FILE.mcap --lines` shows every tick. Then a recording
# killed with SIGKILL mid-run (a paced run, so that it is mid-run) is read to its last complete record,
# every state in it equal to the trace, and replays to its end with a warning; a recorder stopped mid-run
# says how many states it lacks; one started after the run began says at which tick its recording begins;
# a run that waits for an observer nobody starts is refused.
# usage: record.sh --exe PURSUIT [--other OTHER_PURSUIT (the world and agents from it)]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
source "$here/script_args.sh"
script_args record.sh "exe other" "$@"
script=record.sh case_name=${other:+record_other_vendor} limit=240
case_name=${case_name:-record}
work="$(mktemp -d /tmp/pursuit-record.XXXXXX)" ns="pursuit-record-$$-$RANDOM" fail_log="$work/record.err"
# shellcheck source=../integration/harness.sh
source "$root/tests/integration/harness.sh"
node_modules="$root/tests/browser/node_modules"
[ -d "$node_modules/@mcap/core" ] || fail "tests/browser has no node_modules (run.sh test runs npm ci there)"
mcap_check() { NODE_PATH="$node_modules" node "$root/tests/browser/mcap_check.js" "$@"; }

# The recorder is up once its file has the header, the schemas and the channels (the flusher's first write).
recording_started() { [ -s "$1" ]; }

# start_recorder NAME: `record` to NAME.mcap, up once its file is begun; its pid in $recorder.
start_recorder() {
  ( on "$exe" record --domain 14 --out "$work/$1.mcap" --timeout 200 > "$work/$1.rec.out" 2> "$work/$1.rec.err" ) &
  recorder=$!
  wait_until 10 recording_started "$work/$1.mcap" || fail "record wrote nothing to $1.mcap within 10 s"
}
# finish_runs NAME: the recorder ($recorder) and the launch in the background ($run) of NAME both exit 0.
finish_runs() {
  local status=0
  wait "$recorder" || status=$?
  fail_log="$work/$1.rec.err"
  [ "$status" -eq 0 ] || fail "the record of the $1 run exited $status, not 0"
  status=0
  wait "$run" || status=$?
  [ "$status" -eq 0 ] || { fail_log="$work/$1.launch.err"; fail "the $1 launch exited $status"; }
}
launch_run() {
  local name="$1"; shift
  local status=0
  ( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 14 \
      --out "$work/$name" --timeout 200 "$@" > "$work/$name.launch.out" 2> "$work/$name.launch.err" ) || status=$?
  [ "$status" -eq 0 ] || { fail_log="$work/$name.launch.err"; fail "launch exited $status"; }
}

# 1. A whole run, paced at 10 ms a tick: the recorder reads every state, and the file is complete. The
# world's state writer keeps the last sample only (DESIGN §7) and waits for no observer, so a recorder kept
# off the CPU for longer than a tick of an unpaced run (0.8 ms) skips states, which this shared machine can
# do; the pace leaves it 10 ms.
start_recorder full
launch_run full --min-tick-ms 10 --observers 1
rec_status=0
wait "$recorder" || rec_status=$?
fail_log="$work/full.rec.err"
[ "$rec_status" -eq 0 ] || fail "record exited $rec_status after the run, not 0"
check "record ended with the run: $(tail -n 1 "$work/full.rec.err")"
mcap_check --file "$work/full.mcap" --states "$work/full.states.jsonl" || fail "the recording (mcap_check.js)"
ticks=$(wc -l < "$work/full/trace.jsonl")
python3 "$here/state_poll.py" compare "$work/full.states.jsonl" "$work/full/trace.jsonl" --min "$ticks" \
  --groups previous || fail "the recorded states are not the trace's"
check "every one of the trace's $ticks ticks recorded, each equal to its line"
"$exe" replay "$work/full.mcap" --lines --speed 1000 > "$work/replay.out" 2> "$work/replay.err" ||
  fail "replay of the recording exited $?"
python3 - "$work/replay.out" "$work/full/trace.jsonl" <<'PY' || fail "replay FILE.mcap --lines"
import json, re, sys
shown = {tuple(map(int, m.groups())) for m in re.finditer(r"^episode (\d+) tick (\d+) ", open(sys.argv[1]).read(), re.M)}
trace = {(t["episode"], t["tick"]) for t in map(json.loads, open(sys.argv[2]))}
if not trace <= shown:
    sys.exit(f"replay did not show {len(trace - shown)} of the trace's ticks, e.g. {sorted(trace - shown)[:3]}")
print(f"  ok: replay FILE.mcap --lines showed all {len(trace)} ticks of the trace")
PY

# 2. Killed mid-run: a run paced at 25 ms a tick (about 6 s), the recorder killed -9 once its file holds 40
# world states; the run goes on to its end, for its trace.
start_recorder cut
( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 14 \
    --out "$work/cut" --timeout 200 --min-tick-ms 25 --observers 1 > "$work/cut.launch.out" 2> "$work/cut.launch.err" ) &
run=$!
# The world states in the file so far: its Message records (opcode 5) of channel 2, up to a cut record.
states_in() {
  python3 - "$1" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
at, states = 8, 0
while at + 9 <= len(data):
    op, length = data[at], struct.unpack_from("<Q", data, at + 1)[0]
    if at + 9 + length > len(data):
        break
    if op == 5 and struct.unpack_from("<H", data, at + 9)[0] == 2:
        states += 1
    at += 9 + length
print(states)
PY
}
grown() { [ "$(states_in "$work/cut.mcap")" -ge 40 ]; }
wait_until 60 grown || fail "the recording never held 40 world states"
kill -9 "$recorder"
wait "$recorder" 2>/dev/null || true
run_status=0
wait "$run" || run_status=$?
[ "$run_status" -eq 0 ] || { fail_log="$work/cut.launch.err"; fail "the paced launch exited $run_status"; }
check "record killed -9 mid-run at $(stat -c %s "$work/cut.mcap") bytes"
mcap_check --cut --file "$work/cut.mcap" --states "$work/cut.states.jsonl" || fail "the cut recording (mcap_check.js --cut)"
python3 "$here/state_poll.py" compare "$work/cut.states.jsonl" "$work/cut/trace.jsonl" --min 10 \
  --groups previous || fail "the cut recording's states are not the trace's"
"$exe" replay "$work/cut.mcap" --lines --speed 1000 > "$work/cut.replay.out" 2> "$work/cut.replay.err" ||
  fail "replay of the cut recording exited $?"
grep -q "cut short" "$work/cut.replay.err" || fail "replay of the cut recording gave no warning"
check "the cut recording replays to its end: $(grep -c '^episode' "$work/cut.replay.out") states, $(cat "$work/cut.replay.err")"
# 3. A recorder stopped (SIGSTOP) while ticks of a paced run go by misses their states: when the run is over it
# says how many states are not in its file, and the file is still whole.
start_recorder gap
( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 14 \
    --out "$work/gap" --timeout 200 --min-tick-ms 10 --observers 1 > "$work/gap.launch.out" 2> "$work/gap.launch.err" ) &
run=$!
some_states() { [ "$(states_in "$work/gap.mcap")" -ge 10 ]; }
wait_until 60 some_states || fail "the recording never held 10 world states"
kill -STOP "$recorder"
traced() { cat "$work/gap/trace.jsonl.tmp" "$work/gap/trace.jsonl" 2> /dev/null | wc -l; }
ticks_passed() { [ "$(traced)" -ge 60 ]; }
wait_until 60 ticks_passed || { kill -CONT "$recorder"; fail "the paced run never passed 60 ticks"; }
kill -CONT "$recorder"
finish_runs gap
mcap_check --file "$work/gap.mcap" --states "$work/gap.states.jsonl" > /dev/null || fail "the gapped recording (mcap_check.js)"
# Whether the stop costs states is the vendor's (Fast DDS drops what its one-sample history replaced; Cyclone
# keeps a sample until every reliable reader has it): the states missing from the file and what the
# recorder said must agree.
said="$(python3 - "$work/gap.states.jsonl" "$work/gap/trace.jsonl" "$work/gap.rec.err" <<'PY'
import json, re, sys
got = {(s["episode"], s["tick"]) for s in map(json.loads, open(sys.argv[1]))}
trace = {(t["episode"], t["tick"]) for t in map(json.loads, open(sys.argv[2]))}
said = re.search(r"(\d+) world states of the run never reached", open(sys.argv[3]).read())
missing = len(trace - got)
if (missing > 0) != (said is not None):
    sys.exit(f"{missing} states are missing from the file, but the recorder said: {said.group(0) if said else 'nothing'}")
if said and int(said.group(1)) > missing:
    sys.exit(f"the recorder said {said.group(1)} states were missed, the file lacks {missing}")
print(f"{missing} of {len(trace)} states missed" + (f", and it said {said.group(1)}" if said else ""))
PY
)" || fail "what a stopped recorder said: $said"
check "a recorder stopped mid-run: $said"

# 4. A recorder started after the run began (no --observers: the run waits for nobody) says where its
# recording begins, and that is where the file's states begin. Paced at 25 ms a tick, the run goes on for
# seconds after the recorder starts, for discovery to match them.
( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 14 \
    --out "$work/late" --timeout 200 --min-tick-ms 25 > "$work/late.launch.out" 2> "$work/late.launch.err" ) &
run=$!
late_ticks() { [ "$(cat "$work/late/trace.jsonl.tmp" "$work/late/trace.jsonl" 2> /dev/null | wc -l)" -ge 20 ]; }
wait_until 60 late_ticks || fail "the paced run never passed 20 ticks"
start_recorder late
finish_runs late
mcap_check --file "$work/late.mcap" --states "$work/late.states.jsonl" > /dev/null || fail "the late recording (mcap_check.js)"
said="$(python3 - "$work/late.states.jsonl" "$work/late.rec.err" <<'PY'
import json, re, sys
first = next((s["episode"], s["tick"]) for s in map(json.loads, open(sys.argv[1])) if "tick" in s)
said = re.search(r"the recording begins at episode (\d+) tick (\d+)", open(sys.argv[2]).read())
if not said:
    sys.exit(f"its first state is episode {first[0]} tick {first[1]}, and it said nothing of a late start")
if tuple(map(int, said.groups())) != first:
    sys.exit(f"it said {said.group(0)}, its first state is episode {first[0]} tick {first[1]}")
print(said.group(0))
PY
)" || fail "what a late recorder said: $said"
check "a recorder started after 20 ticks said: $said"

# 5. A run that waits for an observer nobody starts is refused at --startup-ms, and says why: the agents'
# own readers are not counted as observers.
status=0
( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 1 --domain 14 \
    --out "$work/alone" --timeout 100 --startup-ms 4000 --observers 1 > "$work/alone.launch.out" \
    2> "$work/alone.launch.err" ) || status=$?
fail_log="$work/alone.launch.err"
[ "$status" -eq 1 ] || fail "a launch waiting for an absent observer exited $status, not 1"
grep -q "the observers did not come within 4000 ms: 1 observer awaited (--observers), 0 matched" \
  "$work/alone.launch.err" || fail "the refused launch did not say that the observer was missing"
check "a run awaiting an observer nobody started: refused, $(grep -o '1 observer awaited[^(]*' "$work/alone.launch.err" | head -n 1)"
echo "record.sh: passed"
