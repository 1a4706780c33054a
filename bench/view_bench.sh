#!/usr/bin/env bash
# What watching a run costs the run (issue "watch a run live"), both vendors, in a private network namespace,
# RUNS times (default 5), the four cases of each run one after the other:
#   bare     the paper scenario's lockstep ticks/s (launch, EPISODES fixed-start episodes), nobody watching;
#   clients  the same with `view --serve` and 5 WebSocket clients reading every frame (tests/view/ws_clients.js):
#            the server's own cost;
#   pages_idle  the same with `view --serve` and 5 pages in one headless Chromium (bench/view_pages.js),
#            under SCHED_IDLE (chrt --idle): the browsers take only what the run leaves, and yield at once
#            when a run process wakes, as if they were on another machine (nice 19 is not enough: a
#            lockstep tick of 0.8 ms waits for the scheduler's preemption of a niced browser);
#   pages    the same at the run's priority, on this same 2-core machine: the server's cost plus five
#            browsers' drawing in software (no GPU); their frames per second.
# Each case's figure is the median over its episodes of ticks / wall time; the ratios are per run (against
# that run's bare case, played in the same minute), each run beginning with another case; the tables give
# the medians over runs. Also the viewer's peak RSS (VmHWM), and the
# page's frame rate on synthetic frames at 80×80 with 12 agents and 400×400 with 200 agents
# (tests/browser/frame_server.js, tests/browser/fps.js).
# usage: bench/view_bench.sh [EPISODES]   (as root, after ./run.sh build and npm ci in tests/browser)
#   RUNS=5  VENDORS="fastdds cyclonedds"  CASES="bare clients pages_idle pages" (bare first in the list)
#   SYNTHETIC=1 (0: no synthetic frame rates)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
episodes="${1:-40}"
runs="${RUNS:-5}"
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

# One case: the run's ticks/s into $rate, the viewer's peak RSS into $rss (none for bare), the pages'
# median frame rate into $fps (pages cases).
play_case() {  # play_case CASE EXE
  local case="$1" exe="$2" watchers=""
  rss=0 fps=0
  if [ "$case" != bare ]; then start_view "$exe"; fi
  case "$case" in
    clients)
      in_ns node "$root/tests/view/ws_clients.js" --url "${url}ws" --clients 5 --seconds 600 > "$work/clients.out" &
      watchers=$! ;;
    pages|pages_idle)
      local nice=()
      [ "$case" = pages_idle ] && nice=(chrt --idle 0)
      "${nice[@]}" ip netns exec "$ns" env NODE_PATH="$node_modules" \
        node "$root/bench/view_pages.js" --url "$url" --pages 5 --seconds 600 > "$work/pages.json" &
      watchers=$!
      for _ in $(seq 1 100); do [ "$(pgrep -c -f 'chromium.*--type=renderer' || true)" -ge 5 ] && break; sleep 0.1; done ;;
  esac
  launch "$exe" "$work/$case"
  rate="$(rate "$work/$case/results.json")"
  if [ -n "$watchers" ]; then wait "$watchers"; fi
  if [ "$case" != bare ]; then stop_view; fi
  case "$case" in pages|pages_idle) fps="$(python3 -c 'import json,statistics,sys; print(statistics.median(json.load(open(sys.argv[1]))["fps"]))' "$work/pages.json")" ;; esac
  return 0
}

rows="$work/rows.jsonl"
read -r -a cases <<< "${CASES:-bare clients pages_idle pages}"
for run in $(seq 1 "$runs"); do
  for v in $vendors; do
    exe="$root/build/$v/cli/pursuit"
    # Each run begins with another case, so that no case always follows the same one.
    shift_by=$(( (run - 1) % ${#cases[@]} ))
    order=("${cases[@]:shift_by}" "${cases[@]:0:shift_by}")
    for c in "${order[@]}"; do
      play_case "$c" "$exe"
      echo "{\"vendor\": \"$v\", \"run\": $run, \"case\": \"$c\", \"rate\": $rate, \"rss_kb\": $rss, \"fps\": $fps}" >> "$rows"
      tail -n 1 "$rows" >&2
    done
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
for k in $(seq 1 "$(( ${SYNTHETIC:-1} ? runs : 0 ))"); do
  echo "{\"synthetic\": \"80x80\", \"fps\": $(fps_of 80 80 12 60)}" >> "$rows"
  echo "{\"synthetic\": \"400x400\", \"fps\": $(fps_of 400 400 200 60)}" >> "$rows"
done

python3 - "$rows" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def m(xs):  # a case left out (CASES) shows nan
    xs = list(xs)
    return statistics.median(xs) if xs else float("nan")
print("| vendor | nobody watching, ticks/s | + view --serve, 5 WebSocket clients | + 5 Chromium pages, SCHED_IDLE | + 5 Chromium pages | page fps (run) | viewer peak RSS |")
print("|---|---|---|---|---|---|---|")
for v in sorted({r["vendor"] for r in rows if "vendor" in r}):
    def of(case, key="rate"):
        return [r[key] for r in rows if r.get("vendor") == v and r.get("case") == case]
    def ratio(case):  # per run, against that run's bare
        return m(r["rate"] / next(b["rate"] for b in rows if b.get("vendor") == v and b.get("case") == "bare"
                                  and b["run"] == r["run"])
                 for r in rows if r.get("vendor") == v and r.get("case") == case)
    print(f"| {v} | {m(of('bare')):.0f} | {m(of('clients')):.0f} (ratio {ratio('clients'):.3f}) | "
          f"{m(of('pages_idle')):.0f} (ratio {ratio('pages_idle'):.3f}) | {m(of('pages')):.0f} (ratio {ratio('pages'):.3f}) | "
          f"{m(of('pages', 'fps')):.1f} (idle: {m(of('pages_idle', 'fps')):.1f}) | "
          f"{max(of('clients', 'rss_kb') + of('pages', 'rss_kb') + [0]) / 1024:.1f} MiB |")
for size in ("80x80", "400x400"):
    fps = [r["fps"] for r in rows if r.get("synthetic") == size]
    if not fps:
        continue
    print(f"synthetic {size}: page fps median {m(fps):.1f} (runs: {', '.join(f'{x:.1f}' for x in fps)})")
PY
