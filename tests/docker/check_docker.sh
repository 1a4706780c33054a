#!/usr/bin/env bash
# check_docker.sh REPO_ROOT — static checks of docker/ (no Docker engine needed):
#   (a) docker/docker-compose.yml, alone and with docker/docker-compose.host.yml, is valid for
#       `docker-compose config` with PURSUIT_DDS=fastdds and =cyclonedds, with no unset variable; the host
#       override puts every service on network_mode host, the base file none;
#   (b) docker/Dockerfile: every COPY/ADD source from the build context exists in the repository, every
#       --from= names a stage (FROM ... AS name) defined before it, every folder the root CMakeLists.txt
#       adds (add_subdirectory, outside options the Dockerfile switches OFF) or names through
#       ${PROJECT_SOURCE_DIR}/... is copied into the build stage, the build stage builds `--target pursuit`,
#       and the last stage copies the pursuit binary from an earlier stage and ends with a non-root USER;
#   (c) every /opt/pursuit/... path in the resolved compose commands exists in the repository at the place
#       the Dockerfile copies it from (config/..., scenarios/...);
#   (d) the pursuer and evader scales equal the number of pursuers and evaders of the scenario they run.
# Exit 0: all good. 1: one line per problem. 77: docker-compose is not installed (checks (a), (c) and (d)
# need it; (b) still runs and a problem there still exits 1). 2: usage.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: check_docker.sh REPO_ROOT" >&2
  exit 2
fi
REPO=$(cd "$1" && pwd)
DOCKERFILE="$REPO/docker/Dockerfile"
BASE="$REPO/docker/docker-compose.yml"
HOST="$REPO/docker/docker-compose.host.yml"
VENDORS=(fastdds cyclonedds)

problems=0
problem() {
  echo "check_docker: $*" >&2
  problems=$((problems + 1))
}
rel() { echo "${1#"$REPO"/}"; }

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# ---- (b) the Dockerfile ---------------------------------------------------------------------------------
# One instruction per line: comment lines dropped (as Docker does, also inside a continuation), continuation
# lines joined.
logical_lines() {
  awk '
    /^[[:space:]]*#/ { next }
    {
      line = $0
      sub(/\r$/, "", line)
      if (line ~ /\\[[:space:]]*$/) { sub(/\\[[:space:]]*$/, "", line); buf = buf line " "; next }
      buf = buf line
      if (buf ~ /[^[:space:]]/) print buf
      buf = ""
    }
    END { if (buf ~ /[^[:space:]]/) print buf }
  ' "$1"
}

# Words of a COPY/ADD argument list: its --flags, then its paths, JSON form or not (no file name of this
# repository has a space).
copy_words() {
  local - args="$1"
  set -f  # no glob expansion of the sources here
  while [[ "$args" =~ ^[[:space:]]*(--[^[:space:]]+)[[:space:]]+(.*)$ ]]; do
    echo "${BASH_REMATCH[1]}"
    args="${BASH_REMATCH[2]}"
  done
  if [[ "$args" =~ ^[[:space:]]*\[ ]]; then
    echo "$args" | sed -e 's/^[[:space:]]*\[//' -e 's/\][[:space:]]*$//' | tr ',' '\n' |
      sed -e 's/^[[:space:]]*"//' -e 's/"[[:space:]]*$//'
  else
    # shellcheck disable=SC2086
    printf '%s\n' $args
  fi
}

declare -A stage_index=()     # stage name -> index
copied_build=()               # top-level names copied from the context into stages that run cmake
declare -a stage_copies=()    # per stage: "src dest" lines from the context, for (c)
final_binary_copy=0
final_user=""
cmake_target_ok=0
cmake_defs=""
check_dockerfile() {
  if [ ! -f "$DOCKERFILE" ]; then
    problem "$(rel "$DOCKERFILE"): missing"
    return
  fi
  local df
  df=$(rel "$DOCKERFILE")
  local stage=-1 line instr args stage_copied=() stage_runs_cmake=0
  local -a stage_context_copies=()
  while IFS= read -r line; do
    instr=$(echo "$line" | awk '{print toupper($1)}')
    args=$(echo "$line" | sed -E 's/^[[:space:]]*[A-Za-z]+[[:space:]]*//')
    case "$instr" in
      FROM)
        if [ "$stage" -ge 0 ] && [ "$stage_runs_cmake" -eq 1 ]; then copied_build+=("${stage_copied[@]}"); fi
        stage=$((stage + 1))
        stage_copied=()
        stage_runs_cmake=0
        stage_context_copies=()
        final_binary_copy=0
        final_user=""
        local name
        name=$(echo "$args" | awk '{ for (i = 1; i < NF; i++) if (toupper($i) == "AS") { print $(i + 1); exit } }')
        if [ -n "$name" ]; then stage_index[$name]=$stage; fi
        ;;
      COPY | ADD)
        if [ "$stage" -lt 0 ]; then problem "$df: $instr before the first FROM"; continue; fi
        local -a words=() flags=() paths=()
        mapfile -t words < <(copy_words "$args")
        local w from=""
        for w in "${words[@]}"; do
          if [ ${#paths[@]} -eq 0 ] && [[ "$w" == --* ]]; then
            flags+=("$w")
            [[ "$w" == --from=* ]] && from="${w#--from=}"
          else
            paths+=("$w")
          fi
        done
        if [ ${#paths[@]} -lt 2 ]; then problem "$df: '$line': a source and a destination are needed"; continue; fi
        local dest="${paths[-1]}" src
        unset 'paths[-1]'
        if [ -n "$from" ]; then
          if [[ "$from" =~ ^[0-9]+$ ]]; then
            [ "$from" -lt "$stage" ] || problem "$df: '$line': --from=$from is not an earlier stage"
          elif [ -z "${stage_index[$from]+x}" ]; then
            problem "$df: '$line': --from=$from names no stage defined before it (FROM ... AS $from)"
          fi
          for src in "${paths[@]}"; do
            if [[ "$dest" == /usr/local/bin/pursuit || ( "$dest" == /usr/local/bin/ && "$(basename "$src")" == pursuit ) ]]; then
              final_binary_copy=1
            fi
          done
          continue
        fi
        for src in "${paths[@]}"; do
          if [ "$instr" = ADD ] && [[ "$src" =~ ^(https?|git)[:@] ]]; then continue; fi
          local clean="${src#./}"
          clean="${clean%/}"
          [ -n "$clean" ] || clean="."
          if [[ "$clean" == /* || "$clean" == ".." || "$clean" == ../* || "$clean" == */../* ]]; then
            problem "$df: '$line': source '$src' is outside the build context (the repository root)"
            continue
          fi
          if [[ "$clean" == *[\*\?\[]* ]]; then
            compgen -G "$REPO/$clean" >/dev/null ||
              problem "$df: '$line': source '$src' matches nothing in the repository"
          elif [ ! -e "$REPO/$clean" ]; then
            problem "$df: '$line': source '$src' does not exist in the repository ($REPO/$clean)"
          fi
          stage_copied+=("${clean%%/*}")
          stage_context_copies+=("$clean $dest")
        done
        stage_copies[stage]=$(printf '%s\n' "${stage_context_copies[@]}")
        ;;
      RUN)
        if [[ "$args" == *"cmake "* ]]; then
          stage_runs_cmake=1
          [[ "$args" =~ --target[[:space:]]+pursuit([[:space:]]|$) ]] && cmake_target_ok=1
          cmake_defs="$cmake_defs $args"
        fi
        ;;
      USER)
        final_user=$(echo "$args" | awk '{print $1}')
        ;;
    esac
  done < <(logical_lines "$DOCKERFILE")
  if [ "$stage" -lt 0 ]; then problem "$df: no FROM"; return; fi
  if [ "$stage_runs_cmake" -eq 1 ]; then copied_build+=("${stage_copied[@]}"); fi
  final_stage=$stage

  [ "$cmake_target_ok" -eq 1 ] || problem "$df: no build stage runs 'cmake --build ... --target pursuit'"
  [ "$stage" -ge 1 ] || problem "$df: a single stage; the runtime stage must be separate from the build stage"
  [ "$final_binary_copy" -eq 1 ] ||
    problem "$df: the last stage does not copy the pursuit binary from a build stage (COPY --from=STAGE ... /usr/local/bin/pursuit)"
  case "$final_user" in
    "") problem "$df: the last stage sets no USER (it would run as root)" ;;
    root | 0 | root:* | 0:*) problem "$df: the last stage runs as root (USER $final_user)" ;;
  esac

  # What the build reads must be copied into the build stage.
  local copied=" ${copied_build[*]:-} "
  is_copied() { [[ "$copied" == *" $1 "* || "$copied" == *" . "* ]]; }
  is_copied CMakeLists.txt || problem "$df: the build stage does not copy CMakeLists.txt"
  local dir cond off
  while read -r dir cond; do
    off=""
    for c in $cond; do
      [[ "$cmake_defs" =~ -D$c(:BOOL)?=(OFF|FALSE|NO|0)([[:space:]]|$) ]] && off=$c
    done
    [ -n "$off" ] && continue
    is_copied "$dir" ||
      problem "$df: the root CMakeLists.txt adds '$dir' (add_subdirectory${cond:+ under if($cond)}) but the build stage does not copy it"
  done < <(awk '
      { line = $0; sub(/#.*/, "", line) }
      line ~ /^[[:space:]]*if[[:space:]]*\(/ { c = line; sub(/^[[:space:]]*if[[:space:]]*\(/, "", c); sub(/\).*/, "", c); stack[++n] = c }
      line ~ /^[[:space:]]*endif[[:space:]]*\(/ { n-- }
      line ~ /^[[:space:]]*add_subdirectory[[:space:]]*\(/ {
        d = line; sub(/^[[:space:]]*add_subdirectory[[:space:]]*\([[:space:]]*/, "", d); sub(/[[:space:]\)].*/, "", d)
        conds = ""; for (i = 1; i <= n; i++) conds = conds " " stack[i]
        print d conds
      }' "$REPO/CMakeLists.txt")
  # ${PROJECT_SOURCE_DIR}/X and ${CMAKE_SOURCE_DIR}/X in the CMake files of what is copied.
  local f top
  for top in ${copied_build[@]+"${copied_build[@]}"}; do
    [ -e "$REPO/$top" ] || continue
    while IFS= read -r f; do
      while read -r ref; do
        is_copied "$ref" ||
          problem "$df: $(rel "$f") reads \${PROJECT_SOURCE_DIR}/$ref, which the build stage does not copy"
      done < <(grep -oE '\$\{(PROJECT|CMAKE)_SOURCE_DIR\}/[A-Za-z0-9._-]+' "$f" | sed -E 's#.*\}/##' | sort -u)
    done < <(find "$REPO/$top" \( -name CMakeLists.txt -o -name '*.cmake' \) -type f)
  done
}
final_stage=-1
check_dockerfile

# ---- (a) compose files, (c) the /opt/pursuit paths, (d) the scales ----------------------------------------
if ! command -v docker-compose >/dev/null 2>&1; then
  if [ "$problems" -gt 0 ]; then
    echo "check_docker: $problems problem(s); docker-compose is not installed, so the compose files were not checked" >&2
    exit 1
  fi
  echo "check_docker: docker-compose is not installed (apt-get install docker-compose): compose checks skipped" >&2
  exit 77
fi

# Where the last stage puts what it copies from the context: "dest src" pairs for /opt/pursuit.
image_map() {
  [ "$final_stage" -ge 0 ] || return 0
  local src dest
  while read -r src dest; do
    [ -n "$src" ] || continue
    case "$dest" in /opt/pursuit*) ;; *) continue ;; esac
    if [ -d "$REPO/$src" ]; then echo "${dest%/} $src"; else
      [[ "$dest" == */ ]] && echo "${dest%/}/$(basename "$src") $src" || echo "$dest $src"
    fi
  done <<<"${stage_copies[$final_stage]:-}"
}
mapfile -t MAP < <(image_map)

# Prints the repository path an image path comes from, or nothing.
repo_path_of() {
  local p="$1" best="" best_src="" dest src
  local entry
  for entry in ${MAP[@]+"${MAP[@]}"}; do
    dest="${entry%% *}"
    src="${entry#* }"
    if [[ "$p" == "$dest" || "$p" == "$dest"/* ]] && [ ${#dest} -gt ${#best} ]; then
      best="$dest"
      best_src="$src"
    fi
  done
  [ -n "$best" ] && echo "$best_src${p#"$best"}"
  return 0
}

# The structural checks of one resolved config: network modes, scales vs the scenario.
# structure MODE LABEL CONFIG_FILE REPO [IMAGE_PATH=REPO_PATH...]
structure() {
  python3 - "$@" <<'PY'
import sys, yaml
mode, label, config, repo = sys.argv[1:5]
mapping = dict(a.split("=", 1) for a in sys.argv[5:])  # image path -> repo path
with open(config) as f:
    cfg = yaml.safe_load(f) or {}
services = cfg.get("services") or {}
for need in ("world", "pursuer", "evader", "viewer"):
    if need not in services:
        print(f"{label}: no service '{need}'")
for name, s in services.items():
    nm = s.get("network_mode")
    if mode == "host" and nm != "host":
        print(f"{label}: service '{name}' is not on network_mode host")
    if mode == "base" and nm is not None:
        print(f"{label}: service '{name}' sets network_mode {nm}; the base file keeps every service on the bridge network")
    if s.get("build") and not s.get("image"):
        print(f"{label}: service '{name}' builds an image but names none")
for role in ("pursuer", "evader"):
    s = services.get(role)
    if not s:
        continue
    cmd = s.get("command") or []
    if isinstance(cmd, str):
        cmd = cmd.split()
    if "--scenario" not in cmd or cmd.index("--scenario") + 1 >= len(cmd):
        print(f"{label}: service '{role}' runs no --scenario")
        continue
    image_path = cmd[cmd.index("--scenario") + 1]
    path = mapping.get(image_path)
    if not path:
        continue  # reported by the path check
    try:
        scenario = yaml.safe_load(open(f"{repo}/{path}")) or {}
    except OSError:
        continue  # reported by the path check
    want = len(scenario.get(role + "s") or [])
    scale = s.get("scale", (s.get("deploy") or {}).get("replicas", 1))
    if scale != want:
        print(f"{label}: service '{role}' starts {scale} container(s) but {path} lists {want} {role}s")
PY
}

for v in "${VENDORS[@]}"; do
  for combo in base host; do
    files=(-f "$BASE")
    label="$(rel "$BASE")"
    if [ "$combo" = host ]; then
      files+=(-f "$HOST")
      label="$label + $(rel "$HOST")"
    fi
    label="$label (PURSUIT_DDS=$v)"
    missing=0
    for f in "$BASE" $([ "$combo" = host ] && echo "$HOST"); do
      [ -f "$f" ] || { problem "$(rel "$f"): missing"; missing=1; }
    done
    [ "$missing" -eq 0 ] || continue
    out="$TMP/config-$v-$combo.yml"
    # `config` validates exactly as `config -q` does and also prints the resolved file, which (c), (d) read.
    if ! PURSUIT_DDS="$v" docker-compose "${files[@]}" config >"$out" 2>"$TMP/err"; then
      problem "$label: invalid: $(tr '\n' ' ' <"$TMP/err")"
      continue
    fi
    if grep -q "variable is not set" "$TMP/err"; then
      problem "$label: $(grep "variable is not set" "$TMP/err" | tr '\n' ' ')"
    fi
    # (c)
    declare -A pathmap=()
    while read -r p; do
      src=$(repo_path_of "$p")
      if [ -z "$src" ]; then
        problem "$label: references $p, but the Dockerfile copies nothing to that place"
      elif [ ! -e "$REPO/$src" ]; then
        problem "$label: references $p, but $src does not exist in the repository"
      else
        pathmap[$p]=$src
      fi
    done < <(grep -oE "/opt/pursuit/[A-Za-z0-9._/-]*[A-Za-z0-9_-]" "$out" | sort -u)
    # (d) and the network modes
    maps=()
    for k in "${!pathmap[@]}"; do maps+=("$k=${pathmap[$k]}"); done
    unset pathmap
    while IFS= read -r msg; do problem "$msg"; done < <(structure "$combo" "$label" "$out" "$REPO" ${maps[@]+"${maps[@]}"})
  done
done

if [ "$problems" -gt 0 ]; then
  echo "check_docker: $problems problem(s)" >&2
  exit 1
fi
echo "check_docker: docker/Dockerfile, docker/docker-compose.yml and docker/docker-compose.host.yml are consistent (${VENDORS[*]})"
