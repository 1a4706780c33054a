#!/usr/bin/env bash
# pursuit — build and run. `./run.sh demo` runs the paper experiment over DDS; `./run.sh test` runs every
# test in both vendors' build trees, then the fuzz smoke runs and the sanitizer trees. Installs the Debian packages the project needs when one is missing
# (idempotent, silent when all are there).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake g++ make python3 iproute2 nftables util-linux docker.io docker-compose mmdebstrap libeigen3-dev libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev
          libcli11-dev libgtest-dev libbenchmark-dev gnuplot-nox
          libfastrtps-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools openssl libssl-dev
          clang-14 libclang-rt-14-dev llvm-14  # libFuzzer, the sanitizers' runtimes, llvm-symbolizer
          dpkg-dev file  # package: dpkg-shlibdeps computes the Depends, CPack finds the ELF files with file
          ccache clang-format clang-tidy  # build: the second vendor tree reuses the first's objects; the habits
          libboost-dev libncurses-dev  # the view: its web server (Boost.Beast) and its terminal (ncurses)
          chromium tmux curl  # the view's tests: a headless browser (npm's playwright-core), a terminal, HTTP
          tshark)  # the test that reads the discovery traffic as Wireshark users do
VENDORS=(fastdds cyclonedds)
JOBS=$(nproc 2>/dev/null || echo 2)

usage() {
  cat <<'TXT'
usage: ./run.sh COMMAND
  demo    the paper experiment over DDS: the world and 12 agent processes, 40 fixed-start episodes of
          YAMAM with Q-learning, then 40 of AGR with shortest (the paper's pairing), one Table 1 beside the
          paper's values, and the figures (pursuit report) in out/demo
  test    build both vendors (build/fastdds, build/cyclonedds) and run the whole ctest in each (with the
          label docker: both images built and every compose case run on the engine of
          scripts/docker-engine.sh, and the Debian packages installed in a container); then, with
          clang, each fuzz target for a few seconds (build/fuzz), the unit tests under AddressSanitizer and
          UndefinedBehaviorSanitizer (build/asan), the bus and runtime tests and one DDS run under
          ThreadSanitizer (build/tsan): docs/reliability.md
  build   configure and build both vendors only
  package build both vendors, then the Debian packages of each with CPack: pursuit-fastdds, pursuit-cyclonedds
          (the executable, scenarios, DDS profiles, IDL) and their -dev packages (libraries, headers, the
          CMake package), in out/package
  bench   build and run the micro-benchmarks (Fast DDS tree)
  format  apply .clang-format to every C++ file of the tree (test fails on a file that is not formatted)
  tidy [REV]
          clang-tidy with the checks of .clang-tidy on the C++ files changed since REV (default HEAD~1; test
          runs it on the files of the last commit)
TXT
}

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "run.sh: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
}

other() { [ "$1" = fastdds ] && echo cyclonedds || echo fastdds; }

# The view's browser tests' packages (tests/browser/package-lock.json: playwright-core drives Debian's
# chromium; ws). Node and npm come with node, not from this list.
browser_tools() {
  command -v npm > /dev/null || { echo "run.sh: npm is needed for the view's browser tests (install nodejs)" >&2; return 1; }
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error > /dev/null)
}

# The two vendor trees compile the same vendor-neutral sources (every module but dds/, and the tests) with the
# same flags: a compiler cache local to build/ compiles each of them once, and the second tree reuses the
# objects (paths relative to the checkout, so a moved checkout still hits).
export CCACHE_DIR="$PWD/build/.ccache" CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=4G
build() {
  install_missing
  for v in "${VENDORS[@]}"; do
    cmake -S . -B "build/$v" -DCMAKE_BUILD_TYPE=Release -DPURSUIT_DDS="$v" \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
      -DPURSUIT_OTHER_EXE="$PWD/build/$(other "$v")/cli/pursuit" >/dev/null
  done
  for v in "${VENDORS[@]}"; do cmake --build "build/$v" -j "$JOBS" >/dev/null; done
}

# The clang trees of `test` (docs/reliability.md): assertions on (-O1 -g, no NDEBUG), our code instrumented,
# only the targets their tests need built.
# Line tables only (file:line in every report), not full debug information: a third of the build time.
CLANG_TREE=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
            "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DPURSUIT_BUILD_BENCH=OFF)
clang_tree() {  # clang_tree DIR CMAKE_ARGS... -- TARGETS...
  local dir="$1" args=() targets=()
  shift
  while [ $# -gt 0 ] && [ "$1" != -- ]; do args+=("$1"); shift; done
  shift
  targets=("$@")
  CC=clang-14 CXX=clang++-14 cmake -S . -B "build/$dir" "${CLANG_TREE[@]}" "${args[@]}" >/dev/null
  cmake --build "build/$dir" -j "$JOBS" --target "${targets[@]}" >/dev/null
}
# A sanitizer finding fails its test; a report names its source lines.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan.supp"

fuzz_and_sanitizers() {  # every stage runs; fails when one failed
  local rc=0
  echo "== fuzz smoke runs (build/fuzz, libFuzzer + ASan + UBSan)"
  clang_tree fuzz -DPURSUIT_DDS=fastdds -DPURSUIT_FUZZ=ON -DPURSUIT_BUILD_TESTS=OFF -- fuzz_scenario fuzz_solve fuzz_wire &&
    ctest --test-dir build/fuzz --output-on-failure -L fuzz || rc=1
  echo "== unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (build/asan)"
  # The unit label but the agreement mutants (a second build of the agreement, which tests the tests),
  # cli.report (gnuplot's plotting), docker.compose_config (no code of ours) and the two largest exhaustive
  # explorations of the agreement (more than half of the tests' time under ASan; the three others and the
  # schedules run the same code).
  clang_tree asan -DPURSUIT_DDS=cyclonedds -DPURSUIT_SANITIZE=address,undefined -- \
    world_tests coordinator_tests agents_tests runtime_tests bus_tests cli_tests view_tests terminal_demo pursuit &&
    ctest --test-dir build/asan --output-on-failure -j "$JOBS" -L unit \
    -E '(_NOT_BUILT$|^coordinator[.]agreement_mutant_|^cli[.]report$|^docker[.]|^AgreementExhaustive[.](ACrashAndAFalseSuspicionAnywhere|AFalseSuspicionAndEarlyTimeouts)$)' ||
    rc=1
  echo "== bus, runtime and DDS tests under ThreadSanitizer (build/tsan)"
  # The unit tests of the executables built there (the bus, the runtime, the view's server and model, the
  # terminal and replay through pursuit; the others' placeholders end in _NOT_BUILT), then two
  # DDS runs, the world and 12 agent processes each instrumented: a plain one, and one with a hostile
  # participant. Cyclone DDS: its threads' own atomics are invisible to TSan (tests/tsan.supp).
  clang_tree tsan -DPURSUIT_DDS=cyclonedds -DPURSUIT_SANITIZE=thread -- runtime_tests bus_tests view_tests terminal_demo \
    pursuit pursuit_inject &&
    ctest --test-dir build/tsan --output-on-failure -j "$JOBS" -L unit -E '(_NOT_BUILT$|^(coordinator|cli|docker)[.])' &&
    ctest --test-dir build/tsan --output-on-failure -R '^dds[.](fixed_start|hostile_messages)$' || rc=1
  return $rc
}

# Every C++ file of the tree (not build outputs).
cxx_files() { find . \( -path ./build -o -path ./out -o -path ./.git \) -prune -o -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print0; }

# The files .clang-format would change, named; fails when there is one.
format_check() {
  local bad
  bad="$(cxx_files | xargs -0 clang-format --dry-run 2>&1 | sed -n 's/^\(.*\):[0-9]*:[0-9]*: warning: .*/\1/p' | sort -u)"
  if [ -n "$bad" ]; then
    echo "run.sh: $(echo "$bad" | wc -l) files are not formatted as .clang-format says (./run.sh format fixes them):" >&2
    echo "$bad" | head -20 >&2
    return 1
  fi
  echo "run.sh: every C++ file is formatted"
}

# clang-tidy (.clang-tidy) on the .cpp files changed since $1 that a build tree compiles: each in the tree that
# has its compile command (the vendor backends are in one tree each).
tidy() {
  local base="$1" changed=() rc=0
  git rev-parse --verify -q "$base^{commit}" >/dev/null || { echo "run.sh tidy: '$base' is no commit" >&2; return 2; }
  mapfile -t changed < <(git diff --name-only --diff-filter=AMR "$base" -- '*.cpp')
  if [ ${#changed[@]} -eq 0 ]; then echo "run.sh tidy: no .cpp file changed since $base"; return 0; fi
  for v in "${VENDORS[@]}"; do
    local mine=()
    for f in "${changed[@]}"; do
      grep -q "\"file\": \"$PWD/$f\"" "build/$v/compile_commands.json" && mine+=("$f")
    done
    [ ${#mine[@]} -eq 0 ] && continue
    echo "run.sh tidy: ${#mine[@]} files changed since $base in build/$v"
    local out
    out="$(clang-tidy -p "build/$v" --quiet "${mine[@]}" 2>&1)" || rc=1
    grep -v '^[0-9]* warnings\? generated' <<<"$out" || true
  done
  return $rc
}

# The demo's DDS traffic stays on this machine: in a private network namespace, made once, when we may create
# one (root; demo_ns names it), otherwise on this machine's network as it is.
demo_ns=""
private_network() {
  local ns="pursuit-demo-$$"
  if [ "$(id -u)" -eq 0 ] && ip netns add "$ns" 2>/dev/null; then
    ip netns exec "$ns" ip link set lo up
    trap 'ip netns pids '"$ns"' 2>/dev/null | xargs -r kill 2>/dev/null; ip netns del '"$ns"' 2>/dev/null || true' EXIT
    demo_ns="$ns"
  fi
}
on_private_network() { if [ -n "$demo_ns" ]; then ip netns exec "$demo_ns" "$@"; else "$@"; fi; }

# The demo watched live: `pursuit view --serve` follows both runs, its page on this machine's
# 127.0.0.1:PORT (PURSUIT_DEMO_PORT, default 8080) while its DDS traffic stays in the namespace
# (scripts/listen-then-exec.py makes the socket here). Nobody has to open it; a busy port only costs the view.
view_pid=""
watch_demo() {
  local port="${PURSUIT_DEMO_PORT:-8080}" exe=build/fastdds/cli/pursuit
  local view=("$exe" view --domain 11 --lines --serve fd:3)
  python3 scripts/listen-then-exec.py "127.0.0.1:$port" \
    ${demo_ns:+ip netns exec "$demo_ns"} "${view[@]}" > out/demo/view.log 2> out/demo/view.err &
  view_pid=$!
  for _ in $(seq 1 100); do
    grep -q "the page is at" out/demo/view.err 2>/dev/null && break
    kill -0 "$view_pid" 2>/dev/null || break
    sleep 0.1
  done
  if grep -q "the page is at" out/demo/view.err; then
    echo "== watch it live: open http://127.0.0.1:$port/ in a browser on this machine"
  else
    echo "run.sh demo: no live view ($(head -n 1 out/demo/view.err)); the demo goes on without it" >&2
    view_pid=""
  fi
}
stop_watching() {
  [ -n "$view_pid" ] || return 0
  kill -INT "$view_pid" 2>/dev/null || true
  wait "$view_pid" 2>/dev/null || echo "run.sh demo: the live view exited $? (out/demo/view.err)" >&2
}

case "${1:-}" in
  demo)
    build
    export FASTRTPS_DEFAULT_PROFILES_FILE="$PWD/config/fastdds/localhost.xml"
    export CYCLONEDDS_URI="file://$PWD/config/cyclonedds/localhost.xml"
    mkdir -p out/demo
    private_network
    watch_demo
    for method in yamam agr; do  # launch runs AGR with shortest, as the paper did
      echo "== $method: world + 12 agent processes over $(build/fastdds/cli/pursuit --version)"
      on_private_network build/fastdds/cli/pursuit launch --scenario scenarios/paper.yaml --episodes 40 \
        --coalition "$method" --domain 11 --out "out/demo/$method" --timeout 600 > /dev/null
      # launch exits 0 when agents died during the run (results.json lost[]); Table 1 is the paper's
      # experiment with all 12 agents only.
      lost="$(python3 bench/lost_agents.py "out/demo/$method/results.json")"
      if [ -n "$lost" ]; then
        echo "run.sh: the $method run lost agents: $lost; its episodes were not played by all 12 agents, so its" \
          "Table 1 would not be the paper's experiment: demo failed (see out/demo/$method/results.json)" >&2
        exit 1
      fi
    done
    stop_watching
    build/fastdds/cli/pursuit report --run out/demo --scenario scenarios/paper.yaml
    ;;
  test)
    build
    status=0
    browser_tools || exit 1
    echo "== habits: formatting, and clang-tidy on the files of the last commit"
    format_check || status=1
    if git rev-parse --verify -q HEAD~1 >/dev/null 2>&1; then tidy HEAD~1 || status=1; fi
    log="$(mktemp)"
    for v in "${VENDORS[@]}"; do
      echo "== ctest: $v"
      ctest --test-dir "build/$v" --output-on-failure -j "$JOBS" 2>&1 | tee -a "$log" || status=1
    done
    fuzz_and_sanitizers 2>&1 | tee -a "$log" || status=1
    # A skipped test is not a passed one: say how many, and why they skipped (their own messages above).
    skipped=$(grep -c '(Skipped)' "$log" || true)
    rm -f "$log"
    if [ "$skipped" -gt 0 ]; then
      echo "run.sh: $skipped tests SKIPPED (the integration and multi-host tests need root for network namespaces)"
    else
      echo "run.sh: no test skipped"
    fi
    exit $status
    ;;
  build)
    build
    ;;
  package)
    build
    rm -rf out/package
    mkdir -p out/package
    for v in "${VENDORS[@]}"; do
      work="$(mktemp -d)"
      (cd "build/$v" && cpack -G DEB -B "$work") >"$work.log" 2>&1 || { cat "$work.log" >&2; exit 1; }
      mv "$work"/*.deb out/package/
      rm -rf "$work" "$work.log"
    done
    for deb in out/package/*.deb; do
      printf '%s  %s bytes  Depends: %s\n' "$deb" "$(stat -c %s "$deb")" "$(dpkg-deb -f "$deb" Depends)"
    done
    ;;
  format)
    cxx_files | xargs -0 clang-format -i
    ;;
  tidy)
    build
    tidy "${2:-HEAD~1}"
    ;;
  bench)
    build
    build/fastdds/bench/coalition_bench
    build/fastdds/bench/simulation_bench
    ;;
  -h|--help|help)
    usage
    ;;
  *)
    usage >&2
    exit 2
    ;;
esac
