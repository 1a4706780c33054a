#!/usr/bin/env bash
# pursuit — build and run. `./run.sh demo` runs the paper experiment over DDS; `./run.sh test` runs every
# test in both vendors' build trees. Installs the Debian packages the project needs when one is missing
# (idempotent, silent when all are there).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake g++ make python3 iproute2 nftables util-linux docker-compose libeigen3-dev libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev
          libcli11-dev libgtest-dev libbenchmark-dev gnuplot-nox
          libfastrtps-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools openssl libssl-dev)
VENDORS=(fastdds cyclonedds)
JOBS=$(nproc 2>/dev/null || echo 2)

usage() {
  cat <<'TXT'
usage: ./run.sh COMMAND
  demo    the paper experiment over DDS: the world and 12 agent processes, 40 fixed-start episodes of
          YAMAM with Q-learning, then 40 of AGR with shortest (the paper's pairing), one Table 1 beside the
          paper's values, and the figures (pursuit report) in out/demo
  test    build both vendors (build/fastdds, build/cyclonedds) and run the whole ctest in each
  build   configure and build both vendors only
  bench   build and run the micro-benchmarks (Fast DDS tree)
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

build() {
  install_missing
  for v in "${VENDORS[@]}"; do
    cmake -S . -B "build/$v" -DCMAKE_BUILD_TYPE=Release -DPURSUIT_DDS="$v" \
      -DPURSUIT_OTHER_EXE="$PWD/build/$(other "$v")/cli/pursuit" >/dev/null
  done
  for v in "${VENDORS[@]}"; do cmake --build "build/$v" -j "$JOBS" >/dev/null; done
}

# Runs "$@" where DDS traffic cannot leave this machine: in a private network namespace when we may create
# one (root), otherwise as it is.
on_private_network() {
  local ns="pursuit-demo-$$"
  if [ "$(id -u)" -eq 0 ] && ip netns add "$ns" 2>/dev/null; then
    ip netns exec "$ns" ip link set lo up
    trap 'ip netns pids '"$ns"' 2>/dev/null | xargs -r kill 2>/dev/null; ip netns del '"$ns"' 2>/dev/null || true' EXIT
    ip netns exec "$ns" "$@"
  else
    "$@"
  fi
}

case "${1:-}" in
  demo)
    build
    export FASTRTPS_DEFAULT_PROFILES_FILE="$PWD/config/fastdds/localhost.xml"
    export CYCLONEDDS_URI="file://$PWD/config/cyclonedds/localhost.xml"
    for method in yamam agr; do  # launch runs AGR with shortest, as the paper did
      echo "== $method: world + 12 agent processes over $(build/fastdds/cli/pursuit --version)"
      on_private_network build/fastdds/cli/pursuit launch --scenario scenarios/paper.yaml --episodes 40 \
        --coalition "$method" --domain 11 --out "out/demo/$method" --timeout 600 > /dev/null
    done
    build/fastdds/cli/pursuit report --run out/demo --scenario scenarios/paper.yaml
    ;;
  test)
    build
    status=0
    log="$(mktemp)"
    for v in "${VENDORS[@]}"; do
      echo "== ctest: $v"
      ctest --test-dir "build/$v" --output-on-failure -j "$JOBS" 2>&1 | tee -a "$log" || status=1
    done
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
