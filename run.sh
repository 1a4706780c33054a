#!/usr/bin/env bash
# pursuit — build and run. `./run.sh demo` runs the paper experiment; `./run.sh test` runs every test.
# Installs the Debian packages the project needs when one is missing (idempotent, silent when all are there).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake g++ make libeigen3-dev libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
          libgtest-dev libbenchmark-dev gnuplot-nox)
BUILD=build
JOBS=$(nproc 2>/dev/null || echo 2)

usage() {
  cat <<'TXT'
usage: ./run.sh COMMAND
  demo    the paper experiment in process: 40 fixed-start episodes (YAMAM vs AGR, Q-learning), Table 1
  test    build and run the whole test suite (ctest)
  build   configure and build only, into build/
  bench   build and run the micro-benchmarks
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

build() {
  install_missing
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" -j "$JOBS" >/dev/null
}

case "${1:-}" in
  demo)
    build
    out=out/demo
    "$BUILD/cli/pursuit" sim --scenario scenarios/paper.yaml --episodes 40 --coalition yamam,agr \
      --planner qlearning --out "$out"
    echo "results: $out/yamam/results.json, $out/agr/results.json"
    ;;
  test)
    build
    ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS"
    ;;
  build)
    build
    ;;
  bench)
    build
    "$BUILD/bench/coalition_bench"
    "$BUILD/bench/simulation_bench"
    ;;
  -h|--help|help)
    usage
    ;;
  *)
    usage >&2
    exit 2
    ;;
esac
