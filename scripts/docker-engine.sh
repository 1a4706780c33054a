#!/usr/bin/env bash
# docker-engine.sh: a private Docker engine on this machine for building and running pursuit's images,
# from Debian's packages alone (no image registry needed: the base images are made with mmdebstrap).
# Run it with no arguments (or -h) for the usage text.
set -euo pipefail

prog="docker-engine.sh"
STATE="${PURSUIT_DOCKER_STATE:-/run/pursuit-docker}"       # socket, pid file, exec root, mode, log
DATA="${PURSUIT_DOCKER_DATA:-/var/lib/pursuit-docker}"     # images, containers, volumes: kept across ups
SOCKET="$STATE/docker.sock"
MIRROR="${PURSUIT_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
SECURITY_MIRROR="${PURSUIT_DEBIAN_SECURITY_MIRROR:-http://deb.debian.org/debian-security}"
START_TIMEOUT=60   # seconds for dockerd to answer on its socket

usage() {
  cat <<EOF
usage: $prog COMMAND [OPTIONS]

One private dockerd (data root $DATA, socket unix://$SOCKET), started in one of two places:
  * build mode (default): in this machine's network namespace with --bridge=none --iptables=false
    --ip-masq=false, so that it creates no interface, address or firewall rule here. Build with
    \`docker build --network host\` and run with \`docker run --network host\`: apt inside reaches the
    package mirror as this machine does.
  * run mode (--netns NS): in network namespace NS (created with lo up when missing, deleted again by
    \`down\`), with bridge networking and iptables there: compose's bridge networks, their addresses and
    every container's traffic stay inside NS, and "network_mode: host" means NS.
The images are kept in the data root, so they survive a switch between the modes and a \`down\`.

commands:
  up [--netns NS]   start the engine in that mode (restarting it when it runs in the other one), wait until
                    it answers, make sure the base images exist; prints DOCKER_HOST=unix://$SOCKET
                    (the only line on stdout). Idempotent.
  down              stop the engine (its containers stop with it) and delete a namespace that \`up\` made.
                    Idempotent; never fails.
  base              make the base images when missing (needs a running engine): debian:bookworm from
                    \`mmdebstrap --variant=minbase --include=ca-certificates bookworm\` (mirrors
                    \$PURSUIT_DEBIAN_MIRROR, default $MIRROR, and \$PURSUIT_DEBIAN_SECURITY_MIRROR),
                    and debian:bookworm-slim from it as Debian's slim images are made: no manuals,
                    documentation but the copyright files, info pages or translations, also in the
                    packages installed on it later (/etc/dpkg/dpkg.cfg.d/pursuit-slim), and apt's
                    downloads and caches deleted after each use (/etc/apt/apt.conf.d/docker-clean)
  status            say whether it runs, in which mode, and which images it holds
  env               print DOCKER_HOST=unix://$SOCKET (for: export "\$($prog env)")

exit status: 0 done; 1 a step failed (with a message naming it); 2 usage; 77 not root (the tests skip).
Packages (installed with apt-get when missing): docker.io, mmdebstrap, iproute2, util-linux.
Environment: PURSUIT_DOCKER_STATE (default /run/pursuit-docker), PURSUIT_DOCKER_DATA (default
/var/lib/pursuit-docker).

Typical test:
  export "\$($prog up --netns dk\$\$)"; trap "$prog down" EXIT
  docker-compose -f docker/docker-compose.yml up
EOF
}

fail() { echo "$prog: $*" >&2; exit 1; }
say() { echo "$prog: $*" >&2; }

need_root() {
  if [ "$(id -u)" -ne 0 ]; then
    say "needs root (dockerd, network namespaces)"
    exit 77
  fi
}

install_missing() {
  local missing=() p
  for p in docker.io mmdebstrap iproute2 util-linux; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]}"
  apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null ||
    fail "apt-get install ${missing[*]} failed"
}

# Debian's client when the PATH has another first: any client speaks to this engine, but the one of the
# same package is the one we know works.
docker_cli() { DOCKER_HOST="unix://$SOCKET" docker "$@"; }

running_pid() {  # prints dockerd's pid when the one this script started still runs
  local pid
  [ -f "$STATE/dockerd.pid" ] || return 1
  pid=$(cat "$STATE/dockerd.pid")
  [ -n "$pid" ] && [ -d "/proc/$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = dockerd ] || return 1
  echo "$pid"
}

alive() { [ -r "/proc/$1/stat" ] && [ "$(awk '{ print $3 }' "/proc/$1/stat")" != Z ]; }  # not a zombie

answers() { docker_cli version --format '{{.Server.Version}}' >/dev/null 2>&1; }

stop_engine() {
  local pid i
  if pid=$(running_pid); then
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 300; i++)); do  # dockerd stops its containers first: up to 10 s each, in parallel
      [ -d "/proc/$pid" ] || break
      sleep 0.1
    done
    if [ -d "/proc/$pid" ]; then
      say "dockerd $pid did not stop in 30 s: killing it"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  rm -f "$STATE/dockerd.pid" "$SOCKET"
  # What a stopped dockerd may leave mounted: the bind mounts of network namespaces in its exec root.
  awk -v root="$STATE/exec/" 'index($2, root) == 1 { print $2 }' /proc/mounts | sort -r |
    while read -r m; do umount -l "$m" 2>/dev/null || true; done
  if [ -f "$STATE/netns-made" ]; then
    local ns
    ns=$(cat "$STATE/netns-made")
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
    rm -f "$STATE/netns-made"
  fi
  rm -f "$STATE/mode"
}

start_engine() {  # start_engine MODE (host | netns:NS)
  local mode="$1" args=() prefix=() pid i
  mkdir -p "$STATE" "$DATA"
  args=(--data-root "$DATA" --exec-root "$STATE/exec" --pidfile "$STATE/dockerd.pid"
        -H "unix://$SOCKET" --storage-driver overlay2 --containerd-namespace pursuit
        --containerd-plugins-namespace pursuit-plugins)
  if [ "$mode" = host ]; then
    args+=(--bridge=none --iptables=false --ip-masq=false --ip6tables=false)
  else
    local ns="${mode#netns:}"
    if ! ip netns list | awk '{print $1}' | grep -qx "$ns"; then
      ip netns add "$ns" || fail "cannot create network namespace $ns"
      echo "$ns" > "$STATE/netns-made"
    fi
    ip -n "$ns" link set lo up
    # nsenter, not `ip netns exec`: the latter remounts /sys, hiding the cgroup mounts, and dockerd then
    # stops with "Devices cgroup isn't mounted".
    prefix=(nsenter "--net=/run/netns/$ns")
    args+=(--ip6tables=false)
  fi
  # setsid: the engine outlives the shell that started it (and its Ctrl-C); the log keeps its reasons.
  # 9>&-: it must not inherit the lock of this command.
  setsid "${prefix[@]}" dockerd "${args[@]}" >"$STATE/dockerd.log" 2>&1 < /dev/null 9>&- &
  # A background job is no group leader, so setsid does not fork and nsenter execs: this is dockerd's pid.
  pid=$!
  echo "$mode $DATA" > "$STATE/mode"
  for ((i = 0; i < START_TIMEOUT * 10; i++)); do
    answers && return 0
    alive "$pid" || break  # it stopped: its log says why
    sleep 0.1
  done
  say "dockerd stopped, or did not answer on $SOCKET within ${START_TIMEOUT} s; the end of its log ($STATE/dockerd.log):"
  tail -n 15 "$STATE/dockerd.log" >&2 || true
  stop_engine
  exit 1
}

# The slim base as Debian's own -slim images are made: dpkg keeps no manuals, documentation (but the
# copyright files), info pages or translations, now or in any later apt-get install of an image built on it.
SLIM_DPKG_CFG='path-exclude=/usr/share/man/*
path-exclude=/usr/share/doc/*
path-include=/usr/share/doc/*/copyright
path-exclude=/usr/share/info/*
path-exclude=/usr/share/locale/*
path-exclude=/usr/share/lintian/*'
SLIM_RECIPE=2  # raise it when the recipe below changes
# And apt keeps neither the packages it downloaded nor its binary caches (as in Debian's images).
SLIM_APT_CFG='DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";'

make_base() {
  local tmp
  if ! docker_cli image inspect debian:bookworm >/dev/null 2>&1; then
    tmp=$(mktemp -d)
    say "making the base image debian:bookworm with mmdebstrap (a minute or two)"
    if ! mmdebstrap --quiet --variant=minbase --include=ca-certificates bookworm "$tmp/base.tar" \
         "deb $MIRROR bookworm main" "deb $MIRROR bookworm-updates main" \
         "deb $SECURITY_MIRROR bookworm-security main" >"$tmp/log" 2>&1; then
      tail -n 15 "$tmp/log" >&2
      rm -rf "$tmp"
      fail "mmdebstrap of bookworm failed (mirror $MIRROR)"
    fi
    docker_cli import --change 'CMD ["bash"]' "$tmp/base.tar" debian:bookworm >/dev/null ||
      { rm -rf "$tmp"; fail "docker import of the base image failed"; }
    rm -rf "$tmp"
  fi
  # The label says which recipe made it: a slim base of an older recipe is made again.
  if [ "$(docker_cli image inspect -f '{{index .Config.Labels "io.pursuit.slim"}}' debian:bookworm-slim 2>/dev/null)" \
       != "$SLIM_RECIPE" ]; then
    say "making debian:bookworm-slim from debian:bookworm"
    local id
    id=$(docker_cli create --network none debian:bookworm bash -c "
      set -e
      printf '%s\n' \"\$1\" > /etc/dpkg/dpkg.cfg.d/pursuit-slim
      printf '%s\n' \"\$2\" > /etc/apt/apt.conf.d/docker-clean
      find /usr/share/doc -mindepth 1 -not -name copyright -not -type d -delete
      find /usr/share/doc -mindepth 1 -type d -empty -delete
      rm -rf /usr/share/man/* /usr/share/info/* /usr/share/locale/* /usr/share/lintian/* /var/cache/apt/*.bin
    " slim "$SLIM_DPKG_CFG" "$SLIM_APT_CFG") || fail "docker create of the slim base failed"
    if ! docker_cli start -a "$id" >&2; then
      docker_cli rm -f "$id" >/dev/null 2>&1 || true
      fail "slimming the base image failed"
    fi
    # export | import: one layer, so what was deleted is gone from the image, not only hidden.
    docker_cli export "$id" |
      docker_cli import --change 'CMD ["bash"]' --change "LABEL io.pursuit.slim=$SLIM_RECIPE" - debian:bookworm-slim >/dev/null ||
      { docker_cli rm -f "$id" >/dev/null 2>&1; fail "docker import of the slim base failed"; }
    docker_cli rm -f "$id" >/dev/null
  fi
}

# One command at a time: two tests bringing the engine up at once must not start two dockerds.
locked() {
  mkdir -p "$STATE"
  exec 9>"$STATE/lock"
  flock 9
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  up)
    want=host
    while [ $# -gt 0 ]; do
      case "$1" in
        --netns) [ $# -ge 2 ] && [ -n "$2" ] || { say "--netns needs a name"; exit 2; }; want="netns:$2"; shift 2 ;;
        *) say "up: unknown option '$1'"; exit 2 ;;
      esac
    done
    need_root
    install_missing
    locked
    # The same mode on the same data root: nothing to do.
    if running_pid >/dev/null && [ "$(cat "$STATE/mode" 2>/dev/null)" = "$want $DATA" ] && answers; then
      :
    else
      stop_engine
      start_engine "$want"
    fi
    make_base
    echo "DOCKER_HOST=unix://$SOCKET"
    ;;
  down)
    [ $# -eq 0 ] || { say "down takes no arguments"; exit 2; }
    need_root
    locked
    stop_engine
    ;;
  base)
    need_root
    answers || fail "no engine answers on $SOCKET: run '$prog up' first"
    make_base
    ;;
  status)
    if pid=$(running_pid) && answers; then
      read -r mode data < "$STATE/mode" || true
      echo "running: pid $pid, mode $mode, socket unix://$SOCKET, data ${data:-?}"
      docker_cli image ls --format '  {{.Repository}}:{{.Tag}} {{.Size}}'
    else
      echo "not running (socket unix://$SOCKET, data $DATA)"
      exit 1
    fi
    ;;
  env)
    echo "DOCKER_HOST=unix://$SOCKET"
    ;;
  ""|-h|--help|help)
    usage
    ;;
  *)
    say "unknown command '$cmd'"
    usage >&2
    exit 2
    ;;
esac
