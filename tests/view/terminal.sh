#!/usr/bin/env bash
# The terminal face (view/src/terminal*.cpp) under tmux, on a pane of its own tmux server: terminal_demo's
# synthetic run (panel labels and values, grid letters at the cells the layout puts them, colours, the
# keys), resizes down to a tiny terminal and back, letters without colours (TERM=xterm-mono, NO_COLOR),
# refusals (TERM=dumb, an unknown TERM, stdout not a terminal) with the terminal left as it was, and
# `pursuit replay` of a `pursuit sim` run on the terminal (q, Ctrl-C) and as lines to a pipe. No DDS. Each wait polls
# with a deadline; the whole script runs under a watchdog.
# usage: terminal.sh --demo TERMINAL_DEMO --exe PURSUIT --scenario SCENARIO.yaml --work DIR
set -euo pipefail
if [ -z "${PURSUIT_TERMINAL_WATCHED:-}" ]; then
  PURSUIT_TERMINAL_WATCHED=1 exec timeout -k 5 150 bash "$0" "$@"
fi
demo="" exe="" scenario="" work=""
while [ $# -gt 0 ]; do
  case "$1" in
    --demo) demo="$2"; shift 2 ;;
    --exe) exe="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) echo "terminal.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
for f in "$demo" "$exe" "$scenario"; do [ -f "$f" ] || { echo "terminal.sh: no file '$f'" >&2; exit 2; }; done
[ -n "$work" ] || { echo "terminal.sh: --work DIR is required" >&2; exit 2; }
command -v tmux > /dev/null || { echo "terminal.sh: tmux is not installed; the terminal face cannot be tested" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
socket="pursuit-terminal-$$-$RANDOM"
T() { tmux -L "$socket" -f /dev/null "$@"; }
trap 'T kill-server 2> /dev/null || true; rm -f "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$socket"' EXIT

fail() {
  echo "FAIL: $*" >&2
  [ -f "$work/screen" ] && { echo "--- the pane's last capture:" >&2; cat "$work/screen" >&2; }
  exit 1
}
# start NAME COLSxROWS COMMAND...: runs COMMAND in a new session; NAME.rc gets its exit code, NAME.stty
# the terminal's modes after it (as the shell got them back); the pane then stays, for reading, until the
# server goes.
start() {
  local name="$1" cols="${2%x*}" rows="${2#*x}"
  shift 2
  printf '%q ' "$@" > "$work/$name.cmd"
  T new-session -d -s "$name" -x "$cols" -y "$rows" \
    "bash -c '$(cat "$work/$name.cmd") 2> $work/$name.err; echo \$? > $work/$name.rc; stty -a > $work/$name.stty; read -r _'"
}
capture() { T capture-pane -p -t "$1" > "$work/screen" 2> /dev/null || true; }
# wait_screen NAME SECONDS PATTERN...: until the pane shows every extended regex.
wait_screen() {
  local name="$1" deadline=$((SECONDS + $2)) p ok
  shift 2
  while :; do
    capture "$name"
    ok=1
    for p in "$@"; do grep -qE -- "$p" "$work/screen" || { ok=0; break; }; done
    [ "$ok" = 1 ] && return 0
    [ "$SECONDS" -lt "$deadline" ] || fail "$name: the screen never showed '$p'"
    sleep 0.1
  done
}
# wait_exit NAME SECONDS CODE: until the command ended, with CODE; the terminal then back in cooked mode,
# its cursor shown (tmux reads what the command wrote last on its own time: waited for too).
wait_exit() {
  local deadline=$((SECONDS + $2))
  until [ -s "$work/$1.rc" ] && [ -s "$work/$1.stty" ]; do
    [ "$SECONDS" -lt "$deadline" ] || { capture "$1"; fail "$1 did not exit within $2 s"; }
    sleep 0.1
  done
  [ "$(cat "$work/$1.rc")" = "$3" ] || fail "$1 exited $(cat "$work/$1.rc"), expected $3: $(cat "$work/$1.err")"
  grep -qE '(^| )icanon( |$)' "$work/$1.stty" && grep -qE '(^| )echo( |$)' "$work/$1.stty" ||
    fail "$1 left the terminal without icanon/echo: $(cat "$work/$1.stty")"
  deadline=$((SECONDS + 3))
  until [ "$(T display-message -p -t "$1" '#{cursor_flag}')" = 1 ]; do
    [ "$SECONDS" -lt "$deadline" ] || fail "$1 left the cursor hidden"
    sleep 0.1
  done
}
# char_at ROW COL: the character of the last capture at 1-based ROW and COL.
char_at() { sed -n "${1}p" "$work/screen" | cut -c"$2"; }
# fits COLS ROWS: no captured line wider than COLS, no more than ROWS lines.
fits() {
  local widest
  widest=$(awk '{ if (length($0) > w) w = length($0) } END { print w + 0 }' "$work/screen")
  [ "$widest" -le "$1" ] && [ "$(wc -l < "$work/screen")" -le "$2" ] || fail "the screen does not fit $1x$2 (widest line $widest)"
}
frame() { printf '^\\+%s\\+' "$(printf -- '-%.0s' $(seq "$1"))"; }  # the grid frame's top, COLS wide

echo "== the demo on a colour terminal, 120x40"
start demo 120x40 env TERM=screen-256color "$demo" --paused --pause-at 1:50
wait_screen demo 10 "$(frame 80) replay: demo \(synthetic\)" "status: running" "scenario demo" \
  "seed 7  coalition yamam" "planner qlearning" "digest 0123456789abcdef" "grid 80x80  1 char = 1\.0x2\.2 cells" \
  "episode 0  tick 0  running" "task epoch 0 \(from tick 0\)" "TSD 3\.250  rounds 1  deliveries 56" \
  "coalition$" " A 100: 0 1$" " D 103: 6$" " spare: 7$" "omega 0:0\.10 1:0\.15" "lost 0: none" \
  "replay: paused, 10 ticks/s" "keys: space pause/play  n/-> step" \
  "^A-D evaders  a-d their pursuers  p spare  # wall  \+ part wall  x capture  \. trail$"
fits 120 40
[ "$(T display-message -p -t demo '#{cursor_flag}')" = 0 ] || fail "the cursor is not hidden"
# 80x80 in 80x37 screen cells: grid cell (x, y) at row 2 + y*37/80, column 2 + x (the frame before).
[ "$(char_at 8 17)" = A ] || fail "evader A (15,15) is not at row 8, column 17"
[ "$(char_at 5 26)" = "#" ] || fail "the wall at (24,8..27) is not at row 5, column 26"
[ "$(char_at 26 42)" = "+" ] || fail "the wall at (40..64,54), a third of its blocks, is not a part wall at row 26"
[ "$(char_at 13 42)" = C ] || fail "evader C (40,25) is not at row 13, column 42"
T capture-pane -p -e -t demo > "$work/colours"
sgr() { printf '\e\\[([0-9]+;)*%s(;[0-9]+)*m' "$1"; }  # an SGR sequence that sets attribute $1
grep -qE "$(sgr 7)($(sgr '[0-9]+'))*A" "$work/colours" || fail "evader A is not in reverse video"
grep -qE "$(sgr 31)($(sgr '[0-9]+'))*A" "$work/colours" || fail "evader A is not red"
grep -qE "$(sgr 31)($(sgr '[0-9]+'))*a" "$work/colours" || fail "evader A's pursuers are not red"
grep -qE "$(sgr 32)($(sgr '[0-9]+'))*b" "$work/colours" || fail "evader B's pursuers are not green"
T send-keys -t demo n
wait_screen demo 5 "episode 0  tick 1  running"
T send-keys -t demo Right
wait_screen demo 5 "episode 0  tick 2  running"
T send-keys -t demo + +
wait_screen demo 5 "replay: paused, 40 ticks/s"
T send-keys -t demo -
wait_screen demo 5 "replay: paused, 20 ticks/s"
T send-keys -t demo + + + ' '
wait_screen demo 5 "replay: playing, 160 ticks/s"
# Episode 1: evader D captured at tick 30, pursuer 6 lost at tick 45; episode 0 took 60 ticks.
# (the demo pauses itself at episode 1, tick 50)
wait_screen demo 20 "episode 1  tick 50  running" "replay: paused, 160 ticks/s" " D 103 \(caught t30\):" \
  "lost 1: 6 \(e1 t45\)" "capture ticks e0:60" "task epoch 3 \(from tick 30\)"
grep -qE '^\|[^|]*x[^|]*\|' "$work/screen" || fail "no capture mark x in the grid"

echo "== resized: 80x24, 20x5 (too small), 100x30"
T resize-window -t demo -x 80 -y 24
wait_screen demo 5 "$(frame 49) replay: demo" "1 char = 1\.6x3\.8 cells" "^A-D evaders  a-d pursuers  p spare"
fits 80 24
T resize-window -t demo -x 20 -y 5
wait_screen demo 5 "^terminal too small$" "^need 40x10$" "^have 20x5$"
fits 20 5
T resize-window -t demo -x 100 -y 30
wait_screen demo 5 "$(frame 69) replay: demo" "scenario demo" "1 char = 1\.2x3\.0 cells" "keys: space pause/play"
fits 100 30
T send-keys -t demo q
wait_exit demo 5 0

echo "== letters only: TERM=xterm-mono, NO_COLOR"
start mono 120x40 env TERM=xterm-mono "$demo" --paused
wait_screen mono 10 "$(frame 80) replay: demo" "episode 0  tick 0" "^A-D evaders"
[ "$(char_at 8 17)" = A ] && [ "$(char_at 5 26)" = "#" ] || fail "xterm-mono: the grid's letters are not where they belong"
T capture-pane -p -e -t mono > "$work/colours"
! grep -qE "$(sgr '3[0-7]')" "$work/colours" || fail "xterm-mono: colours were sent"
T send-keys -t mono Escape
wait_exit mono 5 0
start nocolor 120x40 env TERM=screen-256color NO_COLOR=1 "$demo" --paused
wait_screen nocolor 10 "$(frame 80) replay: demo" "episode 0  tick 0"
T capture-pane -p -e -t nocolor > "$work/colours"
! grep -qE "$(sgr '3[0-7]')" "$work/colours" || fail "NO_COLOR: colours were sent"
T send-keys -t nocolor Q
wait_exit nocolor 5 0

echo "== refusals: TERM=dumb, an unknown TERM, stdout not a terminal"
start dumb 80x24 env TERM=dumb "$demo"
wait_exit dumb 5 1
grep -q "TERM='dumb' cannot move the cursor" "$work/dumb.err" || fail "TERM=dumb: $(cat "$work/dumb.err")"
start unknown 80x24 env TERM=no-such-terminal "$demo"
wait_exit unknown 5 1
grep -q "TERM='no-such-terminal': terminfo knows no such terminal" "$work/unknown.err" || fail "unknown TERM: $(cat "$work/unknown.err")"
set +e
"$demo" > "$work/piped.out" 2> "$work/piped.err"
rc=$?
set -e
[ "$rc" = 1 ] && grep -q "stdout is not one" "$work/piped.err" || fail "stdout a file: exit $rc, $(cat "$work/piped.err")"
[ ! -s "$work/piped.out" ] || fail "stdout a file: the view wrote to it"

echo "== pursuit replay of a pursuit sim run"
"$exe" sim --scenario "$scenario" --episodes 1 --coalition yamam --out "$work/run" > "$work/sim.out" 2>&1 ||
  fail "pursuit sim: $(tail -5 "$work/sim.out")"
ticks=$(wc -l < "$work/run/trace.jsonl")
start replay 120x40 env TERM=screen-256color "$exe" replay --run "$work/run" --speed 100
wait_screen replay 30 "$(frame 80) replay: (run |\.\.\.).*/run$" "status: run over" "scenario paper" \
  "seed 7  coalition yamam" "episode 1  tick [0-9]+  run over" "mean omega [0-9.]+ \(tick [0-9]+\)" \
  "keys: space pause/play" "^A-B evaders"
grep -qE '^\|[^|]*#' "$work/screen" || fail "replay: no walls in the grid"
T resize-window -t replay -x 90 -y 28
wait_screen replay 5 "$(frame 59) replay: (run |\.\.\.).*/run$" "status: run over"
fits 90 28
T send-keys -t replay q
wait_exit replay 5 0

echo "== pursuit replay stopped by Ctrl-C mid-run"
start interrupted 120x40 env TERM=screen-256color "$exe" replay --run "$work/run" --paused
wait_screen interrupted 10 "$(frame 80) replay: " "status: map received, waiting for the" "scenario paper"
T send-keys -t interrupted C-c
wait_exit interrupted 5 130

echo "== pursuit replay --lines, on a pipe and on a terminal"
"$exe" replay --run "$work/run" --speed 1000 | cat > "$work/piped.lines"
"$exe" replay --run "$work/run" --speed 1000 --lines > "$work/forced.lines"
cmp -s "$work/piped.lines" "$work/forced.lines" || fail "lines on a pipe differ from --lines"
! grep -q $'\e' "$work/piped.lines" || fail "escape sequences in the lines"
grep -qE "^map 80x80 scenario 'paper' obstacles [0-9]+$" "$work/piped.lines" || fail "no map line"
bad=$(grep -vcE "^(map [0-9]+x[0-9]+ scenario '.*' obstacles [0-9]+|run seed [0-9]+ coalition [a-z]+ scenario digest [0-9a-f]+|episode [0-9]+ tick [0-9]+ task_epoch [0-9]+ agents [0-9]+ phase [0-3])$" "$work/piped.lines" || true)
[ "$bad" = 0 ] || fail "$bad lines of an unknown form: $(head -3 "$work/piped.lines")"
states=$(grep -c '^episode ' "$work/piped.lines")
[ "$states" = $((ticks + 1)) ] || fail "expected $((ticks + 1)) state lines (the trace's $ticks and the run's end), got $states"
start lines 100x30 env TERM=screen-256color "$exe" replay --run "$work/run" --speed 1000 --lines
wait_exit lines 30 0
capture lines
grep -qE "^episode 1 tick [0-9]+ task_epoch [0-9]+ agents [0-9]+ phase 2$" "$work/screen" || fail "--lines on a terminal: no line of the run's end"
! grep -qE '^\+-' "$work/screen" || fail "--lines on a terminal drew the grid"

echo "terminal face: every case passed"
