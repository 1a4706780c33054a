#!/usr/bin/env bash
# `pursuit replay --run DIR` of a `sim` run (no DDS): its lines are the trace's ticks, one line each; its
# /state.json shows, tick by tick, the trace's positions and groups; pause and step hold it; a folder without
# the run's files, a bad --serve and a busy port exit 2 naming the reason. usage: replay.sh --exe PURSUIT
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
source "$here/script_args.sh"
script_args replay.sh "exe" "$@"
work="$(mktemp -d /tmp/pursuit-replay.XXXXXX)"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "replay.sh FAILED: $*" >&2; exit 1; }
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
wait_until() {  # wait_until SECONDS COMMAND...
  local deadline=$(( $(now_ms) + $1 * 1000 )); shift
  until "$@"; do [ "$(now_ms)" -gt "$deadline" ] && return 1; sleep 0.05; done
}
# The port a server started with --serve 127.0.0.1:0 printed ("the page is at http://127.0.0.1:PORT/").
port_of() { grep -oE 'http://127\.0\.0\.1:[0-9]+/' "$1" | head -n 1 | grep -oE '[0-9]+/$' | tr -d /; }

"$exe" sim --scenario "$root/scenarios/paper.yaml" --episodes 2 --out "$work/run" > /dev/null
ticks=$(wc -l < "$work/run/trace.jsonl")

# Lines: the map's two lines, one per trace line, and the run's end.
timeout 60 "$exe" replay --run "$work/run" --lines --speed 1000 > "$work/lines.txt"
[ "$(wc -l < "$work/lines.txt")" -eq $(( ticks + 3 )) ] || fail "$(wc -l < "$work/lines.txt") lines for $ticks ticks"
python3 - "$work/lines.txt" "$work/run/trace.jsonl" <<'PY' || fail "the lines are not the trace's ticks"
import json, sys
lines = open(sys.argv[1]).read().splitlines()
trace = [json.loads(l) for l in open(sys.argv[2])]
assert lines[0] == "map 80x80 scenario 'paper' obstacles 340", lines[0]
assert lines[1].startswith("run seed 7 coalition yamam scenario digest "), lines[1]
for line, t in zip(lines[2:], trace):
    want = f"episode {t['episode']} tick {t['tick']} task_epoch {t['task_epoch']} agents {len(t['agents'])} phase "
    assert line.startswith(want), (line, want)
assert lines[-1].endswith(" phase 2"), lines[-1]
print(f"ok: {len(trace)} ticks, one line each")
PY

# The page's server: every state it shows is the trace's. 20 ticks a second: the poller sees most ticks.
timeout 120 "$exe" replay --run "$work/run" --serve 127.0.0.1:0 --speed 2 > /dev/null 2> "$work/serve.err" &
pids+=($!)
has_port() { [ -n "$(port_of "$1")" ]; }
wait_until 10 has_port "$work/serve.err" || { cat "$work/serve.err" >&2; fail "no URL printed"; }
port="$(port_of "$work/serve.err")"
timeout 120 python3 "$here/state_poll.py" poll "http://127.0.0.1:$port/state.json" "$work/polled.jsonl" --seconds 100
python3 "$here/state_poll.py" compare "$work/polled.jsonl" "$work/run/trace.jsonl" --min $(( ticks / 2 ))
curl -sf "http://127.0.0.1:$port/" > "$work/page.html" || fail "GET / failed"
grep -q '<canvas' "$work/page.html" || fail "GET / is not the page"

# Bad input: exit 2, the reason named.
as_user=()  # expect2 as this user; a privileged port needs an unprivileged one
expect2() {  # expect2 PATTERN ARGS...
  local pattern="$1" status=0; shift
  timeout 30 "${as_user[@]}" "$exe" replay "$@" > /dev/null 2> "$work/bad.err" || status=$?
  [ "$status" -eq 2 ] || fail "replay $* exited $status, not 2"
  grep -q "$pattern" "$work/bad.err" || fail "replay $*: '$(cat "$work/bad.err")' does not say '$pattern'"
  echo "ok: replay $* -> 2: $(head -n 1 "$work/bad.err")"
}
mkdir -p "$work/empty" "$work/half"
cp "$work/run/results.json" "$work/half/"
expect2 "has no trace.jsonl and no results.json" --run "$work/empty" --lines
expect2 "has no trace.jsonl" --run "$work/half" --lines
mkdir -p "$work/mixed"  # the run's trace beside a results.json whose grid is all obstacle
cp "$work/run/trace.jsonl" "$work/mixed/"
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); r["grid"]["rows"]=["#"*r["grid"]["width"]]*r["grid"]["height"]; json.dump(r,open(sys.argv[2],"w"))' \
  "$work/run/results.json" "$work/mixed/results.json"
expect2 "stands on an obstacle of results.json's grid (trace.jsonl and results.json are not of one run)" --run "$work/mixed" --lines
expect2 "port" --run "$work/run" --serve 127.0.0.1:99999 --lines
expect2 "not an IPv4 or IPv6 address" --run "$work/run" --serve 1.2.3:80 --lines
expect2 "in use" --run "$work/run" --serve "127.0.0.1:$port" --lines
# A port below 1024, as a user without the privilege (root may bind it).
if [ "$(id -u)" -eq 0 ]; then
  command -v setpriv > /dev/null || fail "setpriv (util-linux) is needed to run as an unprivileged user"
  chmod 755 "$work" && chmod -R a+rX "$work/run"
  as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
fi
expect2 "permission denied" --run "$work/run" --serve 127.0.0.1:80 --lines
echo "replay.sh: passed"
