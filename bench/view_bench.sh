#!/usr/bin/env bash
# What watching a run costs the run (issue "watch a run live"), both vendors, in a private network namespace,
# RUNS times (default 3), the three cases of each run one after the other:
#   bare     the paper scenario's lockstep ticks/s (launch, EPISODES fixed-start episodes), nobody watching;
#   clients  the same with `view --serve` and 5 WebSocket clients reading every frame (tests/view/ws_clients.js):
#            the server's own cost;
#   pages    the same with `view --serve` and 5 pages in one headless Chromium (bench/view_pages.js) on this
#            same 2-core machine: the server's cost plus five browsers' drawing; their frames per second.
# Each case's figure is the median over its episodes of ticks / wall time; the ratios are per run (same run,
# same machine state), the tables give the medians over runs. Also the viewer's peak RSS (VmHWM), and the
# page's frame rate on synthetic frames at 80×80 with 12 agents and 400×400 with 200 agents
# (tests/browser/frame_server.js, tests/browser/fps.js).
# usage: bench/view_bench.sh [EPISODES]   (as root, after ./run.sh build and npm ci in tests/browser)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-20}"
runs="${RUNS:-3}"
vendors="${VENDORS:-fastdds cyclonedds}"
node_modules="$root/tests/browser/node_modules"
[ -d "$node_modules/playwright-core" ] || { echo "view_bench.sh: run npm ci in tests/browser first" >&2; exit 2; }
work="$(mktemp -d /tmp/pursuit-view-bench.XXXXXX)"
ns="pursuit-view-bench-$$"
trap 'ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$ns" 2>/dev/null; rm -rf "$work"' EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
in_ns() {
  ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" NODE_PATH="$node_modules" "$@"
}
rate() {  # the median over episodes of ticks/s of a results.json
  python3 -c 'import json,statistics,sys; r=json.load(open(sys.argv[1]))
assert not r["lost"], r["lost"]
print(statistics.median(e["ticks"] / (e["wall_us"] / 1e6) for e in r["episodes"]))' "$1"
}
launch() {  # launch EXE OUT
  in_ns "$1" launch --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --domain 21 --out "$2" \
    --timeout 600 > /dev/null 2> "$2.err"
}
start_view() {  # start_view EXE: the view's pid in $view, its URL in $url
  ( exec ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
      CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" \
      "$1" view --domain 21 --lines --serve 127.0.0.1:0 > /dev/null 2> "$work/view.err" ) &
  view=$!  # the view itself: ip netns exec and env exec too
  for _ in $(seq 1 100); do grep -q "the page is at" "$work/view.err" && break; sleep 0.1; done
  url="$(grep -oE 'http://127\.0\.0\.1:[0-9]+/' "$work/view.err" | head -n 1)"
  [ -n "$url" ] || { cat "$work/view.err" >&2; exit 1; }
}
stop_view() {  # the viewer's peak RSS in kB into $rss (not in a subshell: the view is this shell's child)
  rss="$(awk '/VmHWM/ {print $2}' "/proc/$view/status")"
  kill -INT "$view"
  wait "$view" || { echo "view_bench.sh: the view exited $?" >&2; exit 1; }
}

rows="$work/rows.jsonl"
for run in $(seq 1 "$runs"); do
  for v in $vendors; do
    exe="$root/build/$v/cli/pursuit"
    launch "$exe" "$work/bare"
    bare="$(rate "$work/bare/results.json")"
    start_view "$exe"
    in_ns node "$root/tests/view/ws_clients.js" --url "${url}ws" --clients 5 --seconds 600 > "$work/clients.out" &
    clients=$!
    launch "$exe" "$work/clients"
    wait "$clients"
    clients_rate="$(rate "$work/clients/results.json")"
    stop_view
    clients_rss="$rss"
    start_view "$exe"
    in_ns node "$root/bench/view_pages.js" --url "$url" --pages 5 --seconds 600 > "$work/pages.json" &
    pages=$!
    sleep 3  # let the five pages load before the world starts (they also follow a run already begun)
    launch "$exe" "$work/pages"
    wait "$pages"
    pages_rate="$(rate "$work/pages/results.json")"
    stop_view
    pages_rss="$rss"
    python3 - "$v" "$run" "$bare" "$clients_rate" "$pages_rate" "$clients_rss" "$pages_rss" "$work/pages.json" \
      >> "$rows" <<'PY'
import json, statistics, sys
v, run = sys.argv[1], int(sys.argv[2])
bare, clients, pages = (float(x) for x in sys.argv[3:6])
pages_json = json.load(open(sys.argv[8]))
print(json.dumps({"vendor": v, "run": run, "bare": bare, "clients": clients, "pages": pages,
                  "clients_ratio": clients / bare, "pages_ratio": pages / bare,
                  "rss_kb": max(int(sys.argv[6]), int(sys.argv[7])),
                  "page_fps": statistics.median(pages_json["fps"])}))
PY
    tail -n 1 "$rows" >&2
  done
done

# The page's own frame rate on synthetic frames (no run: a grid of 400×400 is beyond today's map bound).
fps_of() {  # fps_of WIDTH HEIGHT AGENTS RATE
  local port=$((18000 + RANDOM % 1000))
  in_ns node "$root/tests/browser/frame_server.js" --page "$root/view/web/index.html" --port "$port" \
    --width "$1" --height "$2" --agents "$3" --rate "$4" > /dev/null 2>&1 &
  local server=$!
  sleep 1
  in_ns node "$root/tests/browser/fps.js" --url "http://127.0.0.1:$port/" | python3 -c 'import json,sys; print(json.load(sys.stdin)["fps"])'
  kill "$server"
}
for k in $(seq 1 "$runs"); do
  echo "{\"synthetic\": \"80x80\", \"fps\": $(fps_of 80 80 12 60)}" >> "$rows"
  echo "{\"synthetic\": \"400x400\", \"fps\": $(fps_of 400 400 200 60)}" >> "$rows"
done

python3 - "$rows" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
m = statistics.median
print("| vendor | nobody watching, ticks/s | view --serve + 5 WebSocket clients | ratio | view --serve + 5 Chromium pages | ratio | page fps (real run) | viewer peak RSS |")
print("|---|---|---|---|---|---|---|---|")
for v in sorted({r["vendor"] for r in rows if "vendor" in r}):
    rs = [r for r in rows if r.get("vendor") == v]
    print(f"| {v} | {m(r['bare'] for r in rs):.0f} | {m(r['clients'] for r in rs):.0f} | "
          f"{m(r['clients_ratio'] for r in rs):.3f} | {m(r['pages'] for r in rs):.0f} | "
          f"{m(r['pages_ratio'] for r in rs):.3f} | {m(r['page_fps'] for r in rs):.1f} | "
          f"{max(r['rss_kb'] for r in rs) / 1024:.1f} MiB |")
for size in ("80x80", "400x400"):
    fps = [r["fps"] for r in rows if r.get("synthetic") == size]
    print(f"synthetic {size}: page fps median {m(fps):.1f} (runs: {', '.join(f'{x:.1f}' for x in fps)})")
PY
