#!/usr/bin/env bash
# compose_run.sh: docker/ on a real Docker engine (scripts/docker-engine.sh), one case per call.
#
# usage: compose_run.sh --exe PURSUIT --vendor fastdds|cyclonedds --case CASE [--episodes N]
#   image    build pursuit:VENDOR from docker/Dockerfile (build mode: `docker build --network host`), check
#            that no build tool is left in it and that `docker run --rm pursuit:VENDOR --help` works; prints
#            its size and build time. The other cases run on the images this case built.
#   bridge   `docker-compose up` of docker/docker-compose.yml (bridge network, --id auto): the world's
#            results.json in the volume has the digests of `pursuit sim` on the same scenario and episodes,
#            and the viewer service followed the run to its end (`docker-compose logs viewer`)
#   host     the same with docker/docker-compose.host.yml, the engine's network namespace as the "host"
#   scale    --scale pursuer=9: the world refuses the run with its reason, and everything has stopped
#            within --startup-ms (PURSUIT_STARTUP_MS) plus a margin
#   kill     mid-run, one pursuer container crashes (its process killed with SIGKILL, as a segfault or the
#            OOM killer would) and another is stopped with `docker kill`: the restart policy brings the
#            first back and it rejoins at a later episode (lost, then on the grid again); Docker takes
#            `docker kill` for a manual stop, ignores the restart policy, and the run goes on without that
#            one (lost, absent to the end); the run finishes and every evader is captured in every episode
#   mixed    docker/docker-compose.mixed.yml: a world of the other vendor's image with VENDOR's agents and
#            viewer (the mixed-vendor run in containers): the digests of `pursuit sim`
# The compose cases run the engine in a network namespace of their own (docker-engine.sh up --netns), so
# that compose's networks, their addresses and the DDS traffic stay inside it. Every case has a watchdog
# and removes its containers, networks and volumes on every exit path.
# Exit 0 passed, 1 failed (one line saying why), 2 usage, 77 not root (no Docker engine: skipped).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
engine="$root/scripts/docker-engine.sh"
exe="" vendor="" case_name="" episodes=6
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --vendor) vendor="$2"; shift 2 ;;
    --case) case_name="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    *) echo "compose_run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "compose_run.sh: --exe '$exe' is not an executable" >&2; exit 2; }
case "$vendor" in fastdds) other=cyclonedds ;; cyclonedds) other=fastdds ;;
  *) echo "compose_run.sh: --vendor '$vendor': expected fastdds or cyclonedds" >&2; exit 2 ;; esac
case "$case_name" in image|bridge|host|scale|kill|mixed) ;;
  *) echo "compose_run.sh: --case '$case_name': expected image, bridge, host, scale, kill or mixed" >&2; exit 2 ;; esac

fail() { echo "compose_run.sh: $case_name ($vendor) FAILED: $*" >&2; exit 1; }
check() { echo "  ok: $*"; }
now_ms() { date +%s%3N; }
# wait_until SECONDS COMMAND...: polls COMMAND every 0.2 s; false when it never held.
wait_until() {
  local end=$(( $(now_ms) + $1 * 1000 )); shift
  until "$@"; do [ "$(now_ms)" -lt "$end" ] || return 1; sleep 0.2; done
}

work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-docker-$case_name.XXXXXX")"
project="pursuit-test-$$"
ns="pursuit-dk-$$"
compose_files=(-f "$root/docker/docker-compose.yml")
compose() { timeout -k 5 120 docker-compose -p "$project" "${compose_files[@]}" "$@"; }
cleanup() {
  local rc=$?
  if [ "$case_name" != image ] && [ -n "${DOCKER_HOST:-}" ]; then
    compose logs --no-color > "$work/compose.log" 2>&1 || true
    if [ $rc -ne 0 ]; then echo "--- the end of docker-compose logs:" >&2; tail -n 40 "$work/compose.log" >&2 || true; fi
    compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  fi
  bash "$engine" down || true
  rm -rf "$work"
  exit $rc
}
trap cleanup EXIT

# ---- image ------------------------------------------------------------------------------------------------
if [ "$case_name" = image ]; then
  set +e; env_line="$(bash "$engine" up)"; rc=$?; set -e
  [ $rc -eq 77 ] && { echo "compose_run.sh: no Docker engine without root: skipped" >&2; exit 77; }
  [ $rc -eq 0 ] || fail "scripts/docker-engine.sh up failed (exit $rc)"
  export "$env_line"
  version="$(sed -n 's/^project(pursuit VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")"
  started=$(now_ms)
  # The watchdog: a fresh build (its apt step, then the compile) takes minutes on 2 cores.
  if ! timeout -k 10 1500 docker build --network host -f "$root/docker/Dockerfile" \
       --build-arg PURSUIT_DDS="$vendor" --build-arg PURSUIT_VERSION="$version" \
       -t "pursuit:$vendor" "$root" > "$work/build.log" 2>&1; then
    tail -n 30 "$work/build.log" >&2
    fail "docker build of pursuit:$vendor failed"
  fi
  seconds=$(( ($(now_ms) - started) / 1000 ))
  size=$(docker image inspect -f '{{.Size}}' "pursuit:$vendor")
  check "pursuit:$vendor built in $seconds s, $(( size / 1000000 )) MB"
  help="$(docker run --rm --network none "pursuit:$vendor" --help)" || fail "docker run --rm pursuit:$vendor --help failed"
  grep -q "Subcommands" <<< "$help" || fail "docker run pursuit:$vendor --help printed no subcommands: $help"
  ver="$(docker run --rm --network none "pursuit:$vendor" --version)" || fail "pursuit --version failed in the image"
  grep -qi "$vendor" <<< "$ver" || fail "pursuit --version in pursuit:$vendor does not name $vendor: $ver"
  check "docker run --rm pursuit:$vendor --help works; --version: $ver"
  # Nothing of the build stage: no compiler, no CMake, no headers, no sources.
  left="$(docker run --rm --network none --entrypoint bash "pursuit:$vendor" -c \
          'for f in /usr/bin/g++ /usr/bin/cmake /usr/bin/make /usr/include/spdlog /usr/include/eigen3 /src; do [ -e "$f" ] && echo "$f"; done; true')"
  [ -z "$left" ] || fail "the runtime image holds build files: $left"
  user="$(docker image inspect -f '{{.Config.User}}' "pursuit:$vendor")"
  [ -n "$user" ] && [ "$user" != root ] && [ "$user" != 0 ] || fail "the image runs as '$user', not a non-root user"
  label="$(docker image inspect -f '{{index .Config.Labels "org.opencontainers.image.version"}}' "pursuit:$vendor")"
  [ "$label" = "$version" ] || fail "label org.opencontainers.image.version is '$label', not $version"
  check "no build tool in the image; user $user; version label $label"
  echo "compose_run.sh: image ($vendor) passed: pursuit:$vendor $(( size / 1000000 )) MB, built in $seconds s"
  exit 0
fi

# ---- the compose cases ------------------------------------------------------------------------------------
set +e; env_line="$(bash "$engine" up --netns "$ns")"; rc=$?; set -e
[ $rc -eq 77 ] && { echo "compose_run.sh: no Docker engine without root: skipped" >&2; exit 77; }
[ $rc -eq 0 ] || fail "scripts/docker-engine.sh up --netns $ns failed (exit $rc)"
export "$env_line"
for v in "$vendor" $([ "$case_name" = mixed ] && echo "$other"); do
  docker image inspect "pursuit:$v" >/dev/null 2>&1 || fail "no image pursuit:$v: run the case 'image' of $v first (ctest: docker.image)"
done
export PURSUIT_DDS="$vendor" PURSUIT_EPISODES="$episodes" PURSUIT_STARTUP_MS=60000 PURSUIT_MIN_TICK_MS=0
export PURSUIT_VIEW_PORT=18080  # in the engine's namespace: nothing of this machine's own is in the way
scale=()
# The viewer's published port (docker-compose.override.yml, which a plain `docker-compose up` reads) in
# every case but host networking, which takes none.
[ "$case_name" = host ] || compose_files+=(-f "$root/docker/docker-compose.override.yml")
case "$case_name" in
  host) compose_files+=(-f "$root/docker/docker-compose.host.yml") ;;
  mixed) compose_files+=(-f "$root/docker/docker-compose.mixed.yml"); export PURSUIT_WORLD_DDS="$other" ;;
  scale) scale=(--scale pursuer=9); export PURSUIT_STARTUP_MS=15000 ;;
  kill) export PURSUIT_EPISODES=8 PURSUIT_MIN_TICK_MS=40 ;;
esac
episodes="$PURSUIT_EPISODES"

container() { compose ps -q "$1" | head -n 1; }
state_of() { docker inspect -f '{{.State.Status}}' "$1" 2>/dev/null; }
world_exited() { [ "$(state_of "$world")" = exited ]; }

started=$(now_ms)
if [ "$case_name" = scale ]; then
  # As a user runs a finite experiment: in the foreground, everything stopped when the world ends, with the
  # world's exit status. The watchdog: --startup-ms plus a margin.
  set +e
  timeout -k 5 $(( PURSUIT_STARTUP_MS / 1000 + 60 )) docker-compose -p "$project" "${compose_files[@]}" \
    up --no-build "${scale[@]}" --exit-code-from world > "$work/up.log" 2>&1
  up_rc=$?
  set -e
  total=$(( $(now_ms) - started ))
  [ $up_rc -ne 124 ] && [ $up_rc -ne 137 ] || fail "docker-compose up still ran $(( total / 1000 )) s after its start (--startup-ms $PURSUIT_STARTUP_MS)"
  world="$(container world)"
  docker logs "$world" > "$work/world.log" 2>&1 || true
  world_rc="$(docker inspect -f '{{.State.ExitCode}}' "$world")"
  [ "$world_rc" -ne 0 ] || fail "the world exited 0 with 9 pursuers for a scenario of 10"
  [ "$up_rc" -eq "$world_rc" ] || fail "docker-compose up --exit-code-from world exited $up_rc, the world $world_rc"
  grep -q "refusing to start the run: not every agent reached every other" "$work/world.log" ||
    fail "the world's log gives no reason for ending: $(tail -n 3 "$work/world.log")"
  grep -q "pursuer 9: the world hears nothing from it" "$work/world.log" || fail "the refusal does not name the missing pursuer 9"
  check "the world refused the run (exit $world_rc), naming the missing pursuer 9: $(grep -m1 "refusing" "$work/world.log" | sed 's/^\[[^]]*\] //')"
  running="$(compose ps -q | xargs -r docker inspect -f '{{.Name}} {{.State.Status}}' | grep -v ' exited$' || true)"
  [ -z "$running" ] || fail "containers not stopped after the world's end: $running"
  limit_ms=$(( PURSUIT_STARTUP_MS + 30000 ))
  [ $total -le $limit_ms ] || fail "docker-compose up returned after $total ms, more than --startup-ms + 30 s"
  check "docker-compose up returned $up_rc after $total ms (--startup-ms $PURSUIT_STARTUP_MS) with every container stopped"
  echo "compose_run.sh: scale ($vendor) passed"
  exit 0
fi
compose up -d --no-build > "$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "docker-compose up failed"; }
world="$(container world)"
[ -n "$world" ] || fail "docker-compose up started no world container"

if [ "$case_name" = kill ]; then
  viewer="$(container viewer)"
  # Mid-run: episode 2 has begun (the viewer prints a line per world state).
  wait_until 90 bash -c "docker logs '$viewer' 2>/dev/null | grep -q '^episode 2 tick 3 '" ||
    fail "the run did not reach tick 3 of episode 2 within 90 s"
  mapfile -t pursuers < <(compose ps -q pursuer)
  [ ${#pursuers[@]} -eq 10 ] || fail "${#pursuers[@]} pursuer containers, not 10"
  id_of() { docker logs "$1" 2>&1 | sed -n 's/.*--id auto: took pursuer id \([0-9]*\) .*/\1/p' | tail -n 1; }
  crashed="${pursuers[2]}" stopped="${pursuers[6]}"
  crashed_id="$(id_of "$crashed")" stopped_id="$(id_of "$stopped")"
  [ -n "$crashed_id" ] && [ -n "$stopped_id" ] || fail "no 'took pursuer id' line in the pursuers' logs"
  kill -KILL "$(docker inspect -f '{{.State.Pid}}' "$crashed")"
  docker kill "$stopped" >/dev/null
  check "episode 2: pursuer $crashed_id crashed (SIGKILL of its process), pursuer $stopped_id stopped by docker kill"
  wait_until 30 bash -c "[ \"\$(docker inspect -f '{{.RestartCount}}' '$crashed')\" -ge 1 ] && [ \"\$(docker inspect -f '{{.State.Status}}' '$crashed')\" = running ]" ||
    fail "the restart policy did not bring the crashed pursuer back within 30 s"
  check "the restart policy started the crashed pursuer again (RestartCount $(docker inspect -f '{{.RestartCount}}' "$crashed"))"
  [ "$(state_of "$stopped")" = exited ] || fail "the pursuer stopped by docker kill is $(state_of "$stopped"), not exited"
  [ "$(docker inspect -f '{{.RestartCount}}' "$stopped")" = 0 ] || fail "the restart policy restarted a container stopped by docker kill"
  wait_until 30 bash -c "[ \"\$(docker inspect -f '{{.State.Health.Status}}' '$world')\" = healthy ]" ||
    fail "the world's health check never said healthy during the run: $(docker inspect -f '{{json .State.Health}}' "$world")"
  check "the world's health check: healthy during the run"
fi

# The watchdog: the run (with its --startup-ms) plus a margin; nothing may outlive it.
limit=$(( PURSUIT_STARTUP_MS / 1000 + 120 ))
wait_until "$limit" world_exited || fail "the world still runs after $limit s"
world_rc="$(docker inspect -f '{{.State.ExitCode}}' "$world")"
elapsed=$(( $(now_ms) - started ))
docker logs "$world" > "$work/world.log" 2>&1 || true

[ "$world_rc" -eq 0 ] || fail "the world exited $world_rc: $(tail -n 3 "$work/world.log")"
docker cp "$world:/data/results" "$work/results" || fail "no /data/results in the world's volume"
check "the world exited 0 after $elapsed ms; results.json copied from the volume"

viewer="$(container viewer)"
# The viewer's page, over HTTP from the engine's network namespace (the published port; on the host network
# the viewer's own): it says the run is over, and it stays up for the page until it is stopped.
page_says_over() {
  ip netns exec "$ns" curl -sf "http://127.0.0.1:$PURSUIT_VIEW_PORT/state.json" > "$work/state.json" 2>/dev/null &&
    grep -q '"status":"over"' "$work/state.json"
}
wait_until 20 page_says_over || fail "the viewer's /state.json does not say the run is over: $(cat "$work/state.json" 2>/dev/null)"
ip netns exec "$ns" curl -sf "http://127.0.0.1:$PURSUIT_VIEW_PORT/" > "$work/page.html" || fail "GET / of the viewer failed"
grep -q '<canvas' "$work/page.html" || fail "the viewer's / is not the page"
[ "$(state_of "$viewer")" = running ] || fail "the viewer is $(state_of "$viewer") after the run: its page should stay"
check "the viewer's page over HTTP from the engine's namespace: /state.json says the run is over, / is the page"
docker stop -t 10 "$viewer" > /dev/null
docker logs "$viewer" > "$work/viewer.log" 2>&1 || true
viewer_rc="$(docker inspect -f '{{.State.ExitCode}}' "$viewer")"
[ "$viewer_rc" -eq 0 ] || fail "the viewer stopped after the run exited $viewer_rc, not 0: $(tail -n 3 "$work/viewer.log")"
grep -q "^map 80x80 scenario 'paper'" "$work/viewer.log" || fail "the viewer did not show the map: $(head -n 3 "$work/viewer.log")"
grep -q "^episode $episodes tick " "$work/viewer.log" || fail "the viewer did not follow the run to episode $episodes"
check "the viewer showed the map and $(grep -c '^episode ' "$work/viewer.log") states, to episode $episodes, and exited 0 when stopped"

if [ "$case_name" = kill ]; then
  rejoined_id="$(id_of "$crashed")"
  [ -n "$rejoined_id" ] || fail "the restarted pursuer's log has no 'took pursuer id' line"
  python3 - "$work/results/results.json" "$episodes" "$crashed_id" "$stopped_id" "$rejoined_id" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
episodes, crashed, stopped, rejoined = (int(x) for x in sys.argv[2:6])
def fail(why): sys.exit(f"compose_run.sh: kill FAILED: {why}")
eps = r["episodes"]
if len(eps) != episodes: fail(f"{len(eps)} episodes played, not {episodes}")
for e in eps:  # paper.yaml: two evaders
    if e["captured"] != 2: fail(f"episode {e['episode']}: {e['captured']} of 2 evaders captured in {e['ticks']} ticks")
def lost_in(v): return [l["episode"] for l in r["lost"] if l["agent"] == v]
def absent_in(v): return [e["episode"] for e in eps if v in e["absent"]]
for v in (crashed, stopped):
    if lost_in(v) != [2]: fail(f"pursuer {v} should be lost once, in episode 2: lost = {r['lost']}")
# The restarted container claims a free id (--id auto): one of the two lost ones.
if rejoined not in (crashed, stopped): fail(f"the restarted pursuer took id {rejoined}, not a free one ({crashed} or {stopped})")
gone = stopped if rejoined == crashed else crashed
if absent_in(gone) != list(range(3, episodes + 1)):
    fail(f"pursuer {gone}, whose container stays stopped, should be absent from episode 3 on: absent in {absent_in(gone)}")
a = absent_in(rejoined)
back = next((n for n in range(3, episodes + 1) if n not in a), None)
if back is None: fail(f"the restarted pursuer (id {rejoined}) never played again: absent in {a}")
if a != list(range(3, back)): fail(f"the restarted pursuer (id {rejoined}) should be absent only until it is back: absent in {a}")
print(f"  ok: {episodes} episodes, every evader captured in each; pursuers {crashed} and {stopped} lost in episode 2; "
      f"the restarted container plays as pursuer {rejoined} from episode {back}; pursuer {gone} absent to the end")
PY
  echo "compose_run.sh: kill ($vendor) passed in $elapsed ms"
  exit 0
fi

# bridge, host, mixed: the digests of `pursuit sim`.
"$exe" sim --scenario "$root/scenarios/paper.yaml" --episodes "$episodes" --out "$work/sim" > "$work/sim.txt" ||
  fail "pursuit sim failed"
python3 - "$work/sim/results.json" "$work/results/results.json" <<'PY' || fail "the digests differ from pursuit sim's"
import json, sys
a = [e["digest"] for e in json.load(open(sys.argv[1]))["episodes"]]
b = [e["digest"] for e in json.load(open(sys.argv[2]))["episodes"]]
print("  sim digests:    ", a)
print("  docker digests: ", b)
if a != b: sys.exit(1)
PY
check "the digests of the $episodes episodes equal pursuit sim's"
echo "compose_run.sh: $case_name ($vendor) passed: $episodes episodes in $elapsed ms from docker-compose up"
