#!/usr/bin/env bash
# `pursuit view --serve` on a `launch` run in a private network namespace (tests/integration/harness.sh), as
# Foxglove clients see it (tests/browser/foxglove_check.js, npm's @foxglove/ws-protocol client): both
# subprotocol names are answered; every advertised channel has a schema that parses; every world state
# received equals the trace's line of its tick (state_poll.py compare) and every /viz/grid message has the
# cells of the world state of its log time; wrong speech mid run gets status errors and the viewer keeps
# serving: the run's end is still seen, a client that comes late gets the latched channels, /state.json
# says the run is over, and Ctrl-C exits 0.
# usage: foxglove.sh --exe PURSUIT [--other OTHER_PURSUIT (the world and agents from it)]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
source "$here/script_args.sh"
script_args foxglove.sh "exe other" "$@"
script=foxglove.sh case_name=view_foxglove limit=300
work="$(mktemp -d /tmp/pursuit-foxglove.XXXXXX)" ns="pursuit-fox-$$-$RANDOM" fail_log="$work/launch.err"
# shellcheck source=../integration/harness.sh
source "$root/tests/integration/harness.sh"
node_modules="$root/tests/browser/node_modules"
[ -d "$node_modules/@foxglove/ws-protocol" ] || fail "tests/browser has no node_modules (run.sh test runs npm ci there)"
in_ns() { ip netns exec "$ns" "$@"; }

( on "$exe" view --domain 13 --serve 127.0.0.1:0 --lines > "$work/view.out" 2> "$work/view.err" ) &
view=$!
url() { grep -oE 'http://127\.0\.0\.1:[0-9]+/' "$work/view.err" | head -n 1; }
has_url() { [ -n "$(url)" ]; }
wait_until 10 has_url || { cat "$work/view.err" >&2; fail "the view printed no URL"; }
base="$(url)"

mkdir -p "$work/fox"
( in_ns timeout 200 env NODE_PATH="$node_modules" node "$root/tests/browser/foxglove_check.js" \
    --url "ws://${base#http://}" --out "$work/fox" --timeout 180 > "$work/fox.out" 2>&1 ) & checker=$!
subscribed() { [ -f "$work/fox/subscribed" ] || ! kill -0 "$checker" 2>/dev/null; }
wait_until 30 subscribed || fail "the Foxglove client never subscribed"
[ -f "$work/fox/subscribed" ] || { cat "$work/fox.out" >&2; fail "the Foxglove check ended before the run"; }
check "a Foxglove client subscribed before the run: $(cat "$work/fox/subscribed")"

status=0
( on "$runner" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 13 \
    --min-tick-ms 30 --out "$work/out" --timeout 200 > "$work/launch.out" 2> "$work/launch.err" ) || status=$?
[ "$status" -eq 0 ] || fail "launch exited $status"
checker_status=0
wait "$checker" || checker_status=$?
cat "$work/fox.out"
[ "$checker_status" -eq 0 ] || fail "the Foxglove check (tests/browser/foxglove_check.js) exited $checker_status"
python3 "$here/state_poll.py" compare "$work/fox/states.jsonl" "$work/out/trace.jsonl" --min 50 --groups previous ||
  fail "the Foxglove client received world states the trace does not have"
in_ns curl -sf "${base}state.json" > "$work/over.json" || fail "GET /state.json failed after the run"
grep -q '"status":"over"' "$work/over.json" || fail "after the run, /state.json says $(cat "$work/over.json")"
check "the viewer still serves after the Foxglove clients' wrong speech: /state.json says the run is over"
kill -INT "$view"
view_status=0
wait "$view" || view_status=$?
[ "$view_status" -eq 0 ] || { cat "$work/view.err" >&2; fail "the view exited $view_status after Ctrl-C, not 0"; }
check "the view exits 0 on Ctrl-C"
echo "foxglove.sh: passed"
