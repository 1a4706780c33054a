#!/usr/bin/env bash
# `pursuit view --serve` on a `launch` run in a private network namespace (tests/integration/harness.sh):
# started before the world, it says it waits; /state.json shows, state by state, the trace's positions and
# groups; a headless Chromium (tests/browser/check_page.js) draws the map within 10 s, its tick advances,
# what it drew equals the trace, a page opened late catches up, no console errors, screenshots kept; 20
# WebSocket clients at once, one leaving mid-stream and one that stops reading, change nothing in the run
# (its digests equal `sim`'s); at the end the view says the run is over and Ctrl-C exits 0.
# usage: serve.sh --exe PURSUIT --artifacts DIR [--other OTHER_PURSUIT (the world and agents from it)]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
source "$here/script_args.sh"
script_args serve.sh "exe other artifacts" "$@"
[ -n "$artifacts" ] || { echo "serve.sh: --artifacts DIR is required" >&2; exit 2; }
script=serve.sh case_name=view_serve limit=300
work="$(mktemp -d /tmp/pursuit-serve.XXXXXX)" ns="pursuit-serve-$$-$RANDOM" fail_log="$work/launch.err"
# shellcheck source=../integration/harness.sh
source "$root/tests/integration/harness.sh"
node_modules="$root/tests/browser/node_modules"
[ -d "$node_modules/playwright-core" ] || fail "tests/browser has no node_modules (run.sh test runs npm ci there)"
rm -rf "$artifacts" && mkdir -p "$artifacts"
episodes=3
"$exe" sim --scenario "$root/scenarios/paper.yaml" --episodes $episodes --out "$work/sim" > /dev/null

( on "$exe" view --domain 12 --serve 127.0.0.1:0 --lines > "$work/view.out" 2> "$work/view.err" ) &
view=$!
url() { grep -oE 'http://127\.0\.0\.1:[0-9]+/' "$work/view.err" | head -n 1; }
has_url() { [ -n "$(url)" ]; }
wait_until 10 has_url || { cat "$work/view.err" >&2; fail "the view printed no URL"; }
base="$(url)"
in_ns() { ip netns exec "$ns" "$@"; }
in_ns curl -sf "${base}state.json" > "$work/waiting.json" || fail "GET /state.json failed"
grep -q '"status":"waiting"' "$work/waiting.json" || fail "before the world: $(cat "$work/waiting.json")"
check "before the world, /state.json says: $(cat "$work/waiting.json")"

# The observers, all before the run starts: the poller, the browser, 20 WebSocket clients.
( in_ns timeout 200 python3 "$here/state_poll.py" poll "${base}state.json" "$work/polled.jsonl" --seconds 180 \
    > "$work/poll.out" 2>&1 ) & poller=$!
( in_ns timeout 200 env NODE_PATH="$node_modules" node "$root/tests/browser/check_page.js" --url "$base" \
    --out "$artifacts" --expect-run-over --timeout 180 --expect-waiting "waiting for a world on domain 12" \
    > "$work/page.out" 2>&1 ) & page=$!
( in_ns timeout 200 env NODE_PATH="$node_modules" node "$here/ws_clients.js" --url "${base}ws" --clients 20 \
    --seconds 180 > "$work/clients.out" 2>&1 ) & clients=$!

# The world starts once the page has said it waits for one (the page gives the map 10 s from then).
page_waits() { [ -f "$artifacts/waiting.seen" ] || ! kill -0 "$page" 2>/dev/null; }
wait_until 60 page_waits || fail "the page never said it was waiting for a world"
[ -f "$artifacts/waiting.seen" ] || { cat "$work/page.out" >&2; fail "the page check ended before the run"; }
check "the page said: $(cat "$artifacts/waiting.seen")"

args=(launch --scenario "$root/scenarios/paper.yaml" --episodes $episodes --domain 12 --min-tick-ms 40
      --out "$work/out" --timeout 200)
status=0
( on "$runner" --log-level warn "${args[@]}" > "$work/launch.out" 2> "$work/launch.err" ) || status=$?
[ "$status" -eq 0 ] || fail "launch exited $status"
python3 - "$work/sim/results.json" "$work/out/results.json" <<'PY' || fail "the run watched is not the run sim plays"
import json, sys
sim, dds = (json.load(open(p)) for p in sys.argv[1:3])
if dds["lost"]:
    sys.exit(f"agents lost: {dds['lost']}")
a, b = ([e["digest"] for e in r["episodes"]] for r in (sim, dds))
if a != b:
    sys.exit(f"digests differ: sim {a}, watched run {b}")
print("  ok: the watched run's digests equal sim's:", b)
PY
wait "$poller" || { cat "$work/poll.out" >&2; fail "the /state.json poller"; }
python3 "$here/state_poll.py" compare "$work/polled.jsonl" "$work/out/trace.jsonl" --min 50 --groups previous ||
  fail "/state.json showed what the trace does not have"
wait "$page" || { cat "$work/page.out" >&2; fail "the page check (tests/browser/check_page.js)"; }
cat "$work/page.out"
python3 "$here/state_poll.py" compare "$artifacts/drawn.jsonl" "$work/out/trace.jsonl" --min 20 --groups previous ||
  fail "the page drew what the trace does not have"
python3 "$here/state_poll.py" compare "$artifacts/late_drawn.jsonl" "$work/out/trace.jsonl" --groups previous ||
  fail "the page opened late drew what the trace does not have"
wait "$clients" || { cat "$work/clients.out" >&2; fail "the WebSocket clients"; }
cat "$work/clients.out"
in_ns curl -sf "${base}state.json" > "$work/over.json" || fail "GET /state.json failed after the run"
grep -q '"status":"over"' "$work/over.json" || fail "after the run, /state.json says $(cat "$work/over.json")"
kill -INT "$view"
view_status=0
wait "$view" || view_status=$?
[ "$view_status" -eq 0 ] || { cat "$work/view.err" >&2; fail "the view exited $view_status after Ctrl-C, not 0"; }
check "the view exits 0 on Ctrl-C after the run it showed was over; screenshots in $artifacts"
echo "serve.sh: passed"
