#!/usr/bin/env bash
# The scaling curve of the in-process simulator (`pursuit sim`, docs/benchmarks.md "The simulator at scale"):
# for each grid (SIZE×SIZE, 8 % seeded random obstacles, bench/scale_scenario.py), each number of agents
# (12 = 10 pursuers + 2 evaders, 125 = 100 + 25, 1250 = 1000 + 250, Ψ = 4) and each planner, it plays
# `pursuit sim --timing` RUNS times and reports the median agent-steps/s, ticks/s, peak RSS (/usr/bin/time -v),
# the agreement's share of the time, the episodes and the captures: a Markdown table on stdout, the data file
# OUT/scale.dat (one row per case) and its plot OUT/scaling.png (`pursuit report --scaling`).
# usage: bench/scale.sh [OUT]   (default out/scale; after a build of VENDOR)
#   RUNS=3         timed runs per case (the figures are their medians)
#   EPISODES=1     episodes per run; when a run of a case plays for less than MIN_SECONDS (1 s; the seconds of
#                  sim's timing line), the case is played again with N × ceil(1.2 × MIN_SECONDS / seconds)
#                  episodes, until a run lasts MIN_SECONDS: that run is the first timed one, every other
#                  timed run of the case plays as many episodes (the table says how many); the shorter
#                  runs are only that measure
#   SIZES="80 256 1024"  AGENTS="12 125 1250" (or P+E, e.g. 40+10)  PLANNERS="shortest qlearning"
#   TIMEOUT=1800   seconds per case, all its runs together; a case past it is reported "timed out after T s"
#   VENDOR=build/fastdds   the build tree whose cli/pursuit runs
#   MAX_TICKS=1000 SEED=7  of the scenarios
#   RSS_EPISODES=0 E > 0: also play the largest case (last of SIZES and of AGENTS), each planner, once for E
#                  episodes with `sim --timing-episodes` and print the RSS after each episode
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs="${RUNS:-3}"
episodes="${EPISODES:-1}"
min_seconds="${MIN_SECONDS:-1}"
sizes="${SIZES:-80 256 1024}"
agents_list="${AGENTS:-12 125 1250}"
planners="${PLANNERS:-shortest qlearning}"
timeout_s="${TIMEOUT:-1800}"
vendor="${VENDOR:-build/fastdds}"
max_ticks="${MAX_TICKS:-1000}"
seed="${SEED:-7}"
rss_episodes="${RSS_EPISODES:-0}"
out="${1:-$root/out/scale}"
case "$vendor" in /*) exe="$vendor/cli/pursuit" ;; *) exe="$root/$vendor/cli/pursuit" ;; esac

usage() { echo "scale.sh: $1" >&2; exit 2; }
[ -x "$exe" ] || usage "$exe is missing: build it first (cmake --build $vendor --target pursuit)"
[ -x /usr/bin/time ] || usage "/usr/bin/time is missing (apt-get install time): it measures the peak RSS"
for n in "$runs" "$episodes" "$timeout_s" "$max_ticks" "$seed" "$rss_episodes"; do
  [[ "$n" =~ ^[0-9]+$ ]] || usage "'$n' is not a whole number (RUNS, EPISODES, TIMEOUT, MAX_TICKS, SEED, RSS_EPISODES)"
done
[ "$runs" -ge 1 ] && [ "$episodes" -ge 1 ] && [ "$timeout_s" -ge 1 ] || usage "RUNS, EPISODES and TIMEOUT must be at least 1"
for p in $planners; do [[ "$p" =~ ^(shortest|qlearning|greedy)$ ]] || usage "planner '$p': shortest, qlearning or greedy"; done
for s in $sizes; do [[ "$s" =~ ^[1-9][0-9]*$ ]] || usage "size '$s' is not a whole number"; done

# "12" → "10 2", "125" → "100 25", "1250" → "1000 250", "P+E" → "P E".
split_agents() {
  case "$1" in
    12) echo "10 2" ;; 125) echo "100 25" ;; 1250) echo "1000 250" ;;
    *+*) [[ "$1" =~ ^([1-9][0-9]*)\+([1-9][0-9]*)$ ]] && echo "${BASH_REMATCH[1]} ${BASH_REMATCH[2]}" ;;
  esac
}
for a in $agents_list; do [ -n "$(split_agents "$a")" ] || usage "agents '$a': 12, 125, 1250 or P+E"; done

mkdir -p "$out/cases" || usage "cannot create $out"
data="$out/scale.dat"
table="$out/scale.md"
echo "grid planner agents pursuers evaders status runs episodes ticks agent_steps_per_s ticks_per_s peak_rss_kib agreement_share captured evaders_total" > "$data"

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$2"; }  # the value of KEY=VALUE in a timing line

# One `pursuit sim --timing` of scenario $1 with planner $2, $3 episodes, at most $4 seconds, its files
# under the prefix $5 (.err, .time); prints the timing line. Returns 0, 124 on a timeout, else sim's status.
play() {
  timeout -k 10 "$4" /usr/bin/time -v -o "$5.time" "$exe" --log-level error sim --scenario "$1" --planner "$2" \
    --episodes "$3" --quiet --timing "${@:6}" > /dev/null 2> "$5.err"
  local rc=$?
  [ $rc -eq 0 ] && grep -m1 '^timing: .* episodes=' "$5.err"
  return $rc
}
peak_kib() { sed -n 's/.*Maximum resident set size (kbytes): *\([0-9]*\).*/\1/p' "$1"; }

# Why a run did not finish, in one line: the timeout, or sim's (or the scenario writer's) error line.
failure() {  # rc prefix
  if [ "$1" -eq 124 ] || [ "$1" -eq 137 ]; then echo "timed out after $timeout_s s"; return; fi
  local line; line="$(grep -v '^timing:' "$2.err" | tail -n 1)"
  if [ "$1" -eq 2 ]; then echo "refused: ${line:-no message}"; else echo "failed (exit $1): ${line:-no message}"; fi
}

row() {  # grid planner agents pursuers evaders status runs episodes ticks steps/s ticks/s rss share captured evaders
  echo "$*" >> "$data"
}
md() { echo "$*" >> "$table"; }
: > "$table"
md "| grid | planner | agents (P+E) | runs | episodes | ticks | agent-steps/s | ticks/s | peak RSS (MiB) | agreement share | epochs | longest epoch agreement (s) | captured |"
md "|---|---|---|---|---|---|---|---|---|---|---|---|---|"

# One case: its scenario, then RUNS timed runs (after a measuring run if the first is too short).
run_case() {  # size planner agents pursuers evaders scenario
  local size=$1 planner=$2 agents=$3 p=$4 e=$5 scenario=$6 grid="${1}x${1}" dir="$out/cases/${1}x${1}-$2-$3"
  local label="| ${size}×${size} | $planner | $agents ($p+$e) |"
  mkdir -p "$dir"
  local began=$SECONDS n=$episodes lines=() rc line k=0
  while [ ${#lines[@]} -lt "$runs" ]; do
    local left=$((timeout_s - (SECONDS - began)))
    k=$((k + 1))
    if [ $left -le 0 ]; then rc=124; else line="$(play "$scenario" "$planner" "$n" "$left" "$dir/run$k")"; rc=$?; fi
    [ $rc -ne 0 ] || [ -n "$line" ] || { echo "no timing line on stderr" >> "$dir/run$k.err"; rc=1; }
    if [ $rc -ne 0 ]; then
      local why; why="$(failure "$rc" "$dir/run$k")"
      [ ${#lines[@]} -gt 0 ] && why="$why (${#lines[@]} of $runs runs done)"
      echo "scale.sh: ${grid} $planner $agents: $why" >&2
      md "$label $why | | | | | | | | | |"
      local status=error
      case $rc in 124 | 137) status=timeout ;; 2) status=refused ;; esac
      row "$grid" "$planner" "$agents" "$p" "$e" "$status" \
        "${#lines[@]}" "$n" - - - - - - -
      return
    fi
    local seconds; seconds="$(field seconds "$line")"
    # Too short to time (before the first timed run): measured again with more episodes, then timed.
    if [ ${#lines[@]} -eq 0 ] && [ "$n" -lt 1000000 ] && awk -v s="$seconds" -v m="$min_seconds" 'BEGIN { exit !(s < m) }'; then
      local more
      more=$(awk -v s="$seconds" -v m="$min_seconds" -v e="$n" \
        'BEGIN { f = 1.2 * m / (s > 0 ? s : 1e-6); f = (f == int(f)) ? f : int(f) + 1; n = e * f; print (n > 1000000 ? 1000000 : n) }')
      echo "scale.sh: ${grid} $planner $agents: $n episodes last $seconds s; now $more episodes a run" >&2
      n=$more
      continue
    fi
    lines+=("$line $(printf 'peak_kib=%s' "$(peak_kib "$dir/run$k.time")")")
  done
  local steps ticks_s rss share ticks captured evaders
  steps="$(for l in "${lines[@]}"; do field agent_steps_per_s "$l"; done | median)"
  ticks_s="$(for l in "${lines[@]}"; do field ticks_per_s "$l"; done | median)"
  rss="$(for l in "${lines[@]}"; do field peak_kib "$l"; done | median)"
  share="$(for l in "${lines[@]}"; do field agreement_share "$l"; done | median)"
  local epochs longest
  epochs="$(for l in "${lines[@]}"; do field epochs "$l"; done | median)"
  longest="$(for l in "${lines[@]}"; do field max_epoch_agreement_seconds "$l"; done | median)"
  # Seeded runs play the same episodes: one value each, unless a run differed (then all, comma-separated).
  ticks="$(for l in "${lines[@]}"; do field ticks "$l"; done | sort -u | paste -sd,)"
  captured="$(for l in "${lines[@]}"; do field captured "$l"; done | sort -u | paste -sd,)"
  evaders="${captured##*/}"
  row "$grid" "$planner" "$agents" "$p" "$e" ok "$runs" "$n" "$ticks" "$steps" "$ticks_s" "$rss" "$share" \
    "$([[ "$captured" == *,* ]] && echo "$captured" || echo "${captured%%/*}")" "$evaders"
  md "$label $runs | $n | $ticks | $(printf '%.0f' "$steps") | $(printf '%.1f' "$ticks_s") |" \
    "$(awk -v k="$rss" 'BEGIN { printf "%.0f", k / 1024 }') | $(awk -v f="$share" 'BEGIN { printf "%.1f %%", 100 * f }') |" \
    "$epochs | $(awk -v s="$longest" 'BEGIN { printf "%.3f", s }') | $captured |"
}

# The scenario of size $1 with $2 pursuers and $3 evaders (planner chosen per run), or why it is not.
scenario_for() {
  local f="$out/cases/scale-${1}x${1}-${2}p${3}e-seed$seed-ticks$max_ticks.yaml"
  [ -s "$f" ] || python3 "$root/bench/scale_scenario.py" --width "$1" --height "$1" --pursuers "$2" --evaders "$3" \
    --max-ticks "$max_ticks" --seed "$seed" --out "$f" 2> "$f.err" || { tail -n 1 "$f.err"; rm -f "$f"; return 1; }
  echo "$f"
}

for size in $sizes; do
  for agents in $agents_list; do
    read -r p e <<< "$(split_agents "$agents")"
    if ! scenario="$(scenario_for "$size" "$p" "$e")"; then
      for planner in $planners; do
        md "| ${size}×${size} | $planner | $agents ($p+$e) | not run: $scenario | | | | | | | | | |"
        row "${size}x${size}" "$planner" "$agents" "$p" "$e" error 0 - - - - - - - -
      done
      continue
    fi
    for planner in $planners; do
      echo "scale.sh: ${size}x${size}, $planner, $agents agents ($p+$e)" >&2
      run_case "$size" "$planner" "$agents" "$p" "$e" "$scenario"
    done
  done
done

echo "pursuit sim at scale ($(date -u +%Y-%m-%d), $(nproc) cores, $("$exe" --version); median of $runs runs; \
seeded scenarios: 8 % obstacles, Ψ = 4, max_ticks $max_ticks, seed $seed)"
echo
cat "$table"
echo
if "$exe" report --scaling "$data" --out "$out" --quiet 2> "$out/report.err"; then
  echo "Data: $data; plot: $out/scaling.png"
else
  echo "Data: $data; no plot: $(tail -n 1 "$out/report.err")"
fi

# RSS across episodes: the largest case once for RSS_EPISODES episodes, the RSS after each episode.
[ "$rss_episodes" -gt 0 ] || exit 0
size="${sizes##* }"; agents="${agents_list##* }"
read -r p e <<< "$(split_agents "$agents")"
scenario="$(scenario_for "$size" "$p" "$e")" || { echo "RSS across episodes: not run: $scenario"; exit 0; }
for planner in $planners; do
  prefix="$out/cases/${size}x${size}-$planner-$agents-rss"
  echo
  echo "RSS after each episode: ${size}×${size}, $planner, $agents agents ($p+$e), $rss_episodes episodes"
  echo
  play "$scenario" "$planner" "$rss_episodes" "$timeout_s" "$prefix" --timing-episodes > /dev/null
  rc=$?
  echo "| episode | ticks | seconds | VmRSS (MiB) | VmHWM (MiB) |"
  echo "|---|---|---|---|---|"
  grep '^timing: .* episode=' "$prefix.err" | while read -r line; do
    printf '| %s | %s | %.2f | %.1f | %.1f |\n' "$(field episode "$line")" "$(field ticks "$line")" \
      "$(field seconds "$line")" "$(awk -v k="$(field vm_rss_kib "$line")" 'BEGIN { print k / 1024 }')" \
      "$(awk -v k="$(field vm_hwm_kib "$line")" 'BEGIN { print k / 1024 }')"
  done
  [ $rc -eq 0 ] || echo "(stopped: $(failure "$rc" "$prefix"))"
  grep '^timing: .* episode=' "$prefix.err" | awk '
    { for (i = 1; i <= NF; ++i) if ($i ~ /^vm_rss_kib=/) { split($i, kv, "="); r[++n] = kv[2] } }
    END { if (n >= 2) printf "VmRSS after episode %d minus after episode 1: %+.1f MiB (%+.1f %%)\n", n, (r[n] - r[1]) / 1024, 100 * (r[n] - r[1]) / r[1] }'
done
