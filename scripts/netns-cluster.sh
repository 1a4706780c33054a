#!/usr/bin/env bash
# netns-cluster.sh: a small cluster of "hosts" made of Linux namespaces on this machine, for multi-host
# tests of DDS programs (one network namespace, hostname and /dev/shm per host; one bridge between them).
# Run it with no arguments (or -h) for the usage text.
set -euo pipefail

prog="netns-cluster.sh"
STATE_ROOT="${NETNS_CLUSTER_STATE:-/tmp/netns-cluster}"
SHM_SIZE="${NETNS_CLUSTER_SHM_SIZE:-256m}"
LOSS_TABLE="netns_cluster_loss"     # bridge tables ${LOSS_TABLE}_hI in the switch netns
MCAST_TABLE="netns_cluster_mcast"   # bridge tables ${MCAST_TABLE}_hI in the switch netns (ip table in
                                    # the host netns for drop-multicast --with-loopback)
PART_TABLE="netns_cluster_partition"  # bridge table in the switch netns (partition/heal)

usage() {
  cat <<EOF
usage: $prog COMMAND ...

A cluster NAME of K "hosts" built from Linux namespaces on this machine, for multi-host DDS tests.
  * switch: network namespace NAME-sw holding bridge br0 (multicast snooping off: multicast floods).
  * host I (1..K): network namespace NAME-hI, interface eth0 = SUBNET.I/24 on a veth to br0 (port vI),
    lo up, routes 224.0.0.0/4 and default via eth0, multicast on; plus a holder process (sleep) with
    its own mount and UTS namespaces: hostname NAME-hI, a private tmpfs on /dev/shm (size $SHM_SIZE) and
    an /etc/hosts naming every host of the cluster. Every process started with "exec NAME I" shares
    host I's network, hostname and /dev/shm; processes of different hosts share none of them.

commands:
  up NAME K [--subnet A.B.C]   create the cluster (SUBNET default 10.77.0; K in 1..253). Fails, after
                               removing whatever it had made, if a step fails; refuses (exit 1, and
                               touches nothing) if a cluster NAME, or one of its namespaces, exists.
  down NAME                    tear down everything of cluster NAME: kills the processes running in its
                               network namespaces (ip netns pids) and its holders (by recorded pid and
                               start time, never by name), deletes the namespaces and the state dir.
                               Idempotent; never fails (works after a partial or failed up).
  exec NAME I CMD [ARG...]     run CMD on host I (nsenter into the holder's mount, UTS and network
                               namespaces), keeping the caller's environment and working directory.
  exec-private-shm NAME I CMD [ARG...]
                               run CMD in host I's network and UTS namespaces (same addresses and
                               hostname) but with a fresh /dev/shm of its own: the "two containers
                               sharing one network namespace" case. Hand-made equivalent:
                                 ip netns exec NAME-hI unshare -m --propagation private \\
                                   sh -c 'mount -t tmpfs tmpfs /dev/shm && exec CMD'
  addr NAME I                  print host I's IPv4 address (e.g. 10.77.0.I)
  pid NAME I                   print the pid of host I's holder (for your own nsenter -t PID ...)
  hosts NAME                   print K
  status NAME                  show hosts, holders, addresses and the nftables rules in force
  drop-multicast NAME I|all [--with-loopback]
                               drop every IPv4 multicast packet (ip daddr 224.0.0.0/4) host I sends
                               to or receives from the wire, silently, at its port of the switch
                               (nftables table bridge ${MCAST_TABLE}_hI in NAME-sw): multicast never
                               travels between host I and the others, but still works between the
                               processes of host I (looped back inside the host). With --with-loopback,
                               drop it instead in host I's own ip input and output hooks (table ip
                               $MCAST_TABLE in NAME-hI), looped-back copies included: then same-host
                               multicast discovery fails too, and Cyclone DDS 0.10 hangs for ever when
                               deleting a participant that has a multicast socket.
  allow-multicast NAME I|all   undo drop-multicast (either kind)
  loss NAME I|all PERCENT      silently drop PERCENT % (integer 0..100) at random of the IPv4/IPv6
                               packets host I sends, at its switch port (table bridge ${LOSS_TABLE}_hI
                               in NAME-sw: numgen random mod 100 < PERCENT drop; ARP is spared, and so
                               is traffic inside host I), as netem loss on host I's interface would:
                               with "all 30" every packet between two hosts is lost with 30 % (a ping
                               round trip with 1-0.7^2 = 51 %); with one host, the packets it sends
                               (each copy of a multicast packet draws on its own). PERCENT 0 removes it.
  partition NAME A[,B...] C[,D...]
                               cut the switch between two groups of hosts: every packet from a host of
                               one group to a host of the other is dropped at the switch (table bridge
                               $PART_TABLE in NAME-sw, each copy of a flooded packet judged at its
                               output port); hosts in neither group still reach both. Replaces an
                               earlier partition.
  heal NAME                    remove the partition

Typical test:
  c=pc\$\$; trap "scripts/$prog down \$c" EXIT
  scripts/$prog up \$c 3 || exit \$?        # 77 = skipped (not root / tools missing)
  scripts/$prog exec \$c 2 ./pong & scripts/$prog exec \$c 1 ./ping \$(scripts/$prog addr \$c 2)
To run one process "on host I" by hand: nsenter -t \$(scripts/$prog pid NAME I) -m -u -n -- CMD

Requires root, iproute2 (ip, bridge/veth support), util-linux (nsenter, unshare, setsid, mount) and
nftables (nft; installed with apt-get when missing, for up/drop-multicast/loss). State lives in
$STATE_ROOT/NAME (override with NETNS_CLUSTER_STATE); /dev/shm size with NETNS_CLUSTER_SHM_SIZE.
Exit status: 0 ok, 1 failure, 2 bad usage, 77 not root or a required tool missing (tests: skipped).
EOF
}

die() { echo "$prog: $*" >&2; exit 1; }
bad_usage() { echo "$prog: $*" >&2; echo "run '$prog -h' for the usage text" >&2; exit 2; }
skip() { echo "$prog: $*" >&2; exit 77; }
log() { echo "$prog: $*" >&2; }

check_name() {
  [[ "$1" =~ ^[A-Za-z][A-Za-z0-9_]{0,19}$ ]] \
    || bad_usage "bad cluster NAME '$1' (a letter, then up to 19 letters, digits or _)"
}

need_root() {
  [ "$(id -u)" -eq 0 ] || skip "$1 needs root (network namespaces, bridges, mounts): skipped"
}

need_tools() {
  local t
  for t in ip nsenter unshare setsid mount; do
    command -v "$t" >/dev/null 2>&1 || skip "'$t' not found (needs iproute2 and util-linux): skipped"
  done
}

need_nft() {
  command -v nft >/dev/null 2>&1 && return 0
  command -v apt-get >/dev/null 2>&1 || skip "'nft' not found and no apt-get to install nftables: skipped"
  log "nft not found: installing nftables with apt-get"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -q nftables >&2; then
    apt-get update -q >&2 || true
    apt-get install -y -q nftables >&2 || skip "could not install nftables: skipped"
  fi
  command -v nft >/dev/null 2>&1 || skip "nftables installed but 'nft' still not found: skipped"
}

state_dir() { echo "$STATE_ROOT/$1"; }

# Network namespaces of cluster NAME that exist now (switch and hosts), whatever the state dir says.
cluster_netns() {
  local name="$1" n
  ip netns list 2>/dev/null | while read -r n _; do
    [[ "$n" == "$name-sw" || "$n" =~ ^$name-h[0-9]+$ ]] && echo "$n"
  done
  return 0
}

netns_exists() { [ -e "/run/netns/$1" ]; }

# Field 22 of /proc/PID/stat (start time in clock ticks since boot): with the pid, names one process.
proc_starttime() {
  local stat
  stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
  stat="${stat##*) }"
  # shellcheck disable=SC2086
  set -- $stat
  echo "${20}"
}

# Holder pid of host I if the recorded process is still that same process; empty otherwise.
holder_pid() {
  local name="$1" i="$2" f pid start now
  f="$(state_dir "$name")/h$i.pid"
  [ -r "$f" ] || return 0
  read -r pid start <"$f" || true
  [[ "${pid:-}" =~ ^[0-9]+$ ]] || return 0
  now="$(proc_starttime "$pid")" || return 0
  [ "$now" = "${start:-}" ] && echo "$pid"
  return 0
}

cluster_k() {
  local f
  f="$(state_dir "$1")/k"
  [ -r "$f" ] || die "no cluster '$1' (no $f; run '$prog up $1 K' first)"
  cat "$f"
}

check_host() {  # NAME I -> validates I against K
  local k
  [[ "$2" =~ ^[0-9]+$ ]] || bad_usage "bad host number '$2'"
  k="$(cluster_k "$1")"
  [ "$2" -ge 1 ] && [ "$2" -le "$k" ] || bad_usage "host $2 out of range 1..$k for cluster $1"
}

hosts_of() {  # NAME I|all -> host numbers
  local k i
  if [ "$2" = all ]; then
    k="$(cluster_k "$1")"
    for ((i = 1; i <= k; i++)); do echo "$i"; done
  else
    check_host "$1" "$2"
    echo "$2"
  fi
}

live_holder() {
  local pid
  pid="$(holder_pid "$1" "$2")"
  [ -n "$pid" ] || die "host $2 of cluster $1 has no live holder process (cluster down or broken?)"
  echo "$pid"
}

# ------------------------------------------------------------------------------------------------ down

kill_pids() {  # PIDS... : TERM, wait up to 3 s, then KILL
  local p alive t
  [ $# -gt 0 ] || return 0
  kill -TERM "$@" 2>/dev/null || true
  for ((t = 0; t < 30; t++)); do
    alive=0
    for p in "$@"; do [ -e "/proc/$p" ] && [ "$(proc_state "$p")" != Z ] && alive=1; done
    [ "$alive" -eq 0 ] && return 0
    sleep 0.1
  done
  kill -KILL "$@" 2>/dev/null || true
  for ((t = 0; t < 20; t++)); do
    alive=0
    for p in "$@"; do [ -e "/proc/$p" ] && [ "$(proc_state "$p")" != Z ] && alive=1; done
    [ "$alive" -eq 0 ] && return 0
    sleep 0.1
  done
  log "warning: some processes did not die: $*"
}

proc_state() {
  local stat
  stat="$(cat "/proc/$1/stat" 2>/dev/null)" || { echo X; return; }
  stat="${stat##*) }"
  echo "${stat%% *}"
}

do_down() {
  local name="$1" sd ns f i pid p
  local -a pids=() nss=()
  sd="$(state_dir "$name")"
  if [ "$(id -u)" -ne 0 ]; then
    log "down: not root, nothing this user could have set up; nothing done"
    return 0
  fi
  mapfile -t nss < <(cluster_netns "$name")
  # Processes in the cluster's network namespaces (this includes holders and everything exec'd).
  for ns in "${nss[@]}"; do
    while read -r p; do
      [[ "$p" =~ ^[0-9]+$ ]] || continue
      [ "$p" -eq $$ ] || [ "$p" -eq "$BASHPID" ] && continue
      pids+=("$p")
    done < <(ip netns pids "$ns" 2>/dev/null || true)
  done
  # Holders recorded in the state dir (also when their namespace name is already gone).
  if [ -d "$sd" ]; then
    for f in "$sd"/h*.pid; do
      [ -e "$f" ] || continue
      i="${f##*/h}"; i="${i%.pid}"
      pid="$(holder_pid "$name" "$i")"
      [ -n "$pid" ] && pids+=("$pid")
    done
  fi
  if [ "${#pids[@]}" -gt 0 ]; then
    mapfile -t pids < <(printf '%s\n' "${pids[@]}" | sort -un)
    kill_pids "${pids[@]}"
  fi
  for ns in "${nss[@]}"; do
    ip netns del "$ns" 2>/dev/null || log "warning: could not delete netns $ns"
  done
  rm -rf "$sd" 2>/dev/null || log "warning: could not remove $sd"
  return 0
}

# -------------------------------------------------------------------------------------------------- up

up_failed() {
  local rc=$?
  trap - EXIT
  if [ "$rc" -ne 0 ]; then
    log "up $UP_NAME failed (status $rc): removing what was made"
    do_down "$UP_NAME"
  fi
  exit "$rc"
}

start_holder() {  # NAME I
  local name="$1" i="$2" ns="$1-h$2" sd pidf t pid start bg
  sd="$(state_dir "$name")"
  pidf="$sd/h$i.pid"
  rm -f "$sd/h$i.self"
  # The shell writes its own pid ($$) and then execs sleep, so the recorded pid is the holder itself
  # whether or not setsid had to fork. ip netns exec and unshare (without --fork) exec in place.
  setsid ip netns exec "$ns" unshare --mount --uts --propagation slave -- sh -c '
      mount -t tmpfs -o "size=$1,mode=1777" tmpfs /dev/shm &&
      mount --bind "$2" /etc/hosts &&
      hostname "$3" &&
      echo $$ > "$4.tmp" && mv "$4.tmp" "$4" &&
      exec sleep infinity' holder "$SHM_SIZE" "$sd/hosts" "$ns" "$sd/h$i.self" \
    </dev/null >/dev/null 2>"$sd/h$i.log" &
  bg=$!
  for ((t = 0; t < 100; t++)); do
    if [ -s "$sd/h$i.self" ]; then
      pid="$(cat "$sd/h$i.self")"
      if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = sleep ]; then
        start="$(proc_starttime "$pid")" || break
        echo "$pid $start" >"$pidf"
        rm -f "$sd/h$i.self"
        [ "$(nsenter -t "$pid" -u hostname)" = "$ns" ] || die "holder of $ns: wrong hostname"
        return 0
      fi
    elif ! kill -0 "$bg" 2>/dev/null; then
      [ -s "$sd/h$i.self" ] || break  # it exited without getting as far as writing its pid
    fi
    sleep 0.05
  done
  die "holder of $ns did not start: $(cat "$sd/h$i.log" 2>/dev/null)"
}

do_up() {
  local name="$1" k="$2" subnet="$3" sd i ns sw="$1-sw" existing
  need_root "up"
  need_tools
  need_nft
  sd="$(state_dir "$name")"
  existing="$(cluster_netns "$name" | tr '\n' ' ')"
  if [ -e "$sd" ] || [ -n "$existing" ]; then
    die "cluster '$name' already exists (state dir $sd${existing:+, namespaces: $existing}); left untouched (run '$prog down $name' first)"
  fi
  UP_NAME="$name"
  trap up_failed EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  mkdir -p "$sd"
  echo "$k" >"$sd/k"
  echo "$subnet" >"$sd/subnet"
  {
    echo "127.0.0.1 localhost"
    echo "::1 localhost ip6-localhost ip6-loopback"
    for ((i = 1; i <= k; i++)); do echo "$subnet.$i $name-h$i"; done
  } >"$sd/hosts"

  ip netns add "$sw"
  ip -n "$sw" link set lo up
  ip -n "$sw" link add br0 type bridge stp_state 0 forward_delay 0 mcast_snooping 0
  ip -n "$sw" link set br0 type bridge mcast_snooping 0
  ip -n "$sw" link set br0 up
  for ((i = 1; i <= k; i++)); do
    ns="$name-h$i"
    ip netns add "$ns"
    ip -n "$sw" link add "v$i" type veth peer name eth0 netns "$ns"
    ip -n "$sw" link set "v$i" master br0
    ip -n "$sw" link set "v$i" up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$subnet.$i/24" dev eth0
    ip -n "$ns" link set eth0 multicast on
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
    ip -n "$ns" route add default dev eth0
  done
  for ((i = 1; i <= k; i++)); do start_holder "$name" "$i"; done
  # Wait until every eth0 is really up (veth carrier) so the first packets are not lost.
  for ((i = 1; i <= k; i++)); do
    local t
    for ((t = 0; t < 100; t++)); do
      ip -n "$name-h$i" -o link show eth0 | grep -q 'state UP' && break
      sleep 0.05
    done
  done
  trap - EXIT INT TERM
  log "cluster $name up: $k host(s) ${subnet}.1..${subnet}.$k on bridge br0 in netns $sw"
}

# ---------------------------------------------------------------------------------------------- others

# nft_replace NETNS FAMILY TABLE < ruleset: (re)create TABLE atomically (one nft transaction).
nft_replace() {
  { echo "table $2 $3 {}"; echo "delete table $2 $3"; cat; } | ip netns exec "$1" nft -f -
}
nft_delete() { ip netns exec "$1" nft delete table "$2" "$3" >/dev/null 2>&1 || true; }

# Where the rules live. A multicast packet a host sends is also looped back to its own sockets
# (IP_MULTICAST_LOOP), and that copy passes the host's ip output and input hooks like the real one (and
# its eth0 ingress hook, where nft reports it as pkttype multicast). Dropping it breaks same-host
# multicast and makes Cyclone DDS 0.10 hang for ever in dds_delete (it wakes its multicast receive
# thread with a packet to itself). And a packet dropped in the sender's own output path is an error
# for the sender (ENOBUFS/EPERM, which ping reports and then sends again), not a silent loss. So
# the wire is filtered where the wire is: in the switch's bridge (family bridge, forward hook, which
# sees every packet between two ports, once per output port for floods), one table per host port:
# iifname vI = sent by host I, oifname vI = delivered to host I.
sw_table() { echo "$1_h$2"; }  # BASE I -> table name in the switch netns

do_drop_multicast() {
  local name="$1" which="$2" mode="$3" i ns hs t
  need_root "drop-multicast"; need_nft
  hs="$(hosts_of "$name" "$which")"
  for i in $hs; do
    ns="$name-h$i"; t="$(sw_table "$MCAST_TABLE" "$i")"
    nft_delete "$name-sw" bridge "$t"; nft_delete "$ns" ip "$MCAST_TABLE"
    if [ "$mode" = wire ]; then
      nft_replace "$name-sw" bridge "$t" <<EOF
table bridge $t {
  chain wire {
    type filter hook forward priority -300; policy accept;
    iifname "v$i" ip daddr 224.0.0.0/4 drop
    oifname "v$i" ip daddr 224.0.0.0/4 drop
  }
}
EOF
    else
      nft_replace "$ns" ip "$MCAST_TABLE" <<EOF
table ip $MCAST_TABLE {
  chain in { type filter hook input priority -300; policy accept; ip daddr 224.0.0.0/4 drop; }
  chain out { type filter hook output priority -300; policy accept; ip daddr 224.0.0.0/4 drop; }
}
EOF
    fi
  done
}

do_allow_multicast() {
  local name="$1" which="$2" i hs
  need_root "allow-multicast"; need_nft
  hs="$(hosts_of "$name" "$which")"
  for i in $hs; do
    nft_delete "$name-sw" bridge "$(sw_table "$MCAST_TABLE" "$i")"; nft_delete "$name-h$i" ip "$MCAST_TABLE"
  done
}

do_loss() {
  local name="$1" which="$2" p="$3" i hs t
  need_root "loss"; need_nft
  [[ "$p" =~ ^[0-9]+$ ]] && [ "$p" -le 100 ] || bad_usage "PERCENT must be an integer 0..100, not '$p'"
  hs="$(hosts_of "$name" "$which")"
  for i in $hs; do
    t="$(sw_table "$LOSS_TABLE" "$i")"
    nft_delete "$name-sw" bridge "$t"
    [ "$p" -eq 0 ] && continue
    nft_replace "$name-sw" bridge "$t" <<EOF
table bridge $t {
  chain wire {
    type filter hook forward priority -200; policy accept;
    iifname "v$i" meta protocol { ip, ip6 } numgen random mod 100 < $p drop
  }
}
EOF
  done
}

do_partition() {
  local name="$1" a="$2" b="$3" i ports_a="" ports_b=""
  need_root "partition"; need_nft
  for i in ${a//,/ }; do check_host "$name" "$i"; ports_a+="${ports_a:+, }\"v$i\""; done
  for i in ${b//,/ }; do check_host "$name" "$i"; ports_b+="${ports_b:+, }\"v$i\""; done
  [ -n "$ports_a" ] && [ -n "$ports_b" ] || bad_usage "partition: two non-empty groups of hosts, e.g. 2 3,4"
  nft_replace "$name-sw" bridge "$PART_TABLE" <<EOF
table bridge $PART_TABLE {
  chain wire {
    type filter hook forward priority -250; policy accept;
    iifname { $ports_a } oifname { $ports_b } drop
    iifname { $ports_b } oifname { $ports_a } drop
  }
}
EOF
}

do_status() {
  local name="$1" k i pid
  k="$(cluster_k "$name")"
  echo "cluster $name: $k host(s), subnet $(cat "$(state_dir "$name")/subnet"), state $(state_dir "$name")"
  for ((i = 1; i <= k; i++)); do
    pid="$(holder_pid "$name" "$i")"
    echo "host $i: netns $name-h$i $(netns_exists "$name-h$i" && echo present || echo MISSING)," \
      "addr $(cat "$(state_dir "$name")/subnet").$i, holder ${pid:-DEAD}," \
      "processes $(ip netns pids "$name-h$i" 2>/dev/null | wc -l)"
    if command -v nft >/dev/null 2>&1 && netns_exists "$name-h$i"; then
      ip netns exec "$name-h$i" nft list ruleset 2>/dev/null | sed 's/^/    /'
    fi
  done
  if command -v nft >/dev/null 2>&1 && netns_exists "$name-sw"; then
    echo "switch $name-sw:"
    ip netns exec "$name-sw" nft list ruleset 2>/dev/null | sed 's/^/    /'
  fi
}

# ------------------------------------------------------------------------------------------------ main

[ $# -ge 1 ] || { usage >&2; exit 2; }
cmd="$1"; shift
case "$cmd" in
  -h|--help|help) usage; exit 0 ;;
  up)
    [ $# -ge 2 ] || bad_usage "usage: $prog up NAME K [--subnet A.B.C]"
    name="$1" k="$2"; shift 2
    subnet="10.77.0"
    while [ $# -gt 0 ]; do
      case "$1" in
        --subnet) [ $# -ge 2 ] || bad_usage "--subnet needs a value"; subnet="$2"; shift 2 ;;
        --subnet=*) subnet="${1#--subnet=}"; shift ;;
        *) bad_usage "up: unknown argument '$1'" ;;
      esac
    done
    check_name "$name"
    [[ "$k" =~ ^[0-9]+$ ]] && [ "$k" -ge 1 ] && [ "$k" -le 253 ] || bad_usage "K must be 1..253, not '$k'"
    [[ "$subnet" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] \
      && [ "${BASH_REMATCH[1]}" -le 255 ] && [ "${BASH_REMATCH[2]}" -le 255 ] && [ "${BASH_REMATCH[3]}" -le 255 ] \
      || bad_usage "--subnet must look like 10.X.Y, not '$subnet'"
    do_up "$name" "$k" "$subnet"
    ;;
  down)
    [ $# -eq 1 ] || bad_usage "usage: $prog down NAME"
    check_name "$1"
    do_down "$1"
    ;;
  exec|exec-private-shm)
    [ $# -ge 3 ] || bad_usage "usage: $prog $cmd NAME I CMD [ARG...]"
    check_name "$1"; need_root "$cmd"; need_tools
    check_host "$1" "$2"
    pid="$(live_holder "$1" "$2")"
    shift 2
    if [ "$cmd" = exec ]; then
      # Entering a mount namespace resets the cwd to its root; --wd puts it back (same filesystem).
      exec nsenter -t "$pid" -m -u -n --wd="$PWD" -- "$@"
    else
      # Host I's mount namespace (its /etc/hosts, /sys) but a new one on top, with a fresh /dev/shm.
      exec nsenter -t "$pid" -m -u -n --wd="$PWD" -- \
        unshare --mount --propagation slave -- sh -c \
        'mount -t tmpfs -o "size=$1,mode=1777" tmpfs /dev/shm || exit 1; shift; exec "$@"' \
        private-shm "$SHM_SIZE" "$@"
    fi
    ;;
  addr)
    [ $# -eq 2 ] || bad_usage "usage: $prog addr NAME I"
    check_name "$1"; check_host "$1" "$2"
    echo "$(cat "$(state_dir "$1")/subnet").$2"
    ;;
  pid)
    [ $# -eq 2 ] || bad_usage "usage: $prog pid NAME I"
    check_name "$1"; check_host "$1" "$2"
    live_holder "$1" "$2"
    ;;
  hosts)
    [ $# -eq 1 ] || bad_usage "usage: $prog hosts NAME"
    check_name "$1"; cluster_k "$1"
    ;;
  status)
    [ $# -eq 1 ] || bad_usage "usage: $prog status NAME"
    check_name "$1"; do_status "$1"
    ;;
  drop-multicast)
    [ $# -ge 2 ] && [ $# -le 3 ] || bad_usage "usage: $prog drop-multicast NAME I|all [--with-loopback]"
    mode=wire
    if [ $# -eq 3 ]; then
      [ "$3" = --with-loopback ] || bad_usage "drop-multicast: unknown argument '$3'"
      mode=all
    fi
    check_name "$1"; do_drop_multicast "$1" "$2" "$mode"
    ;;
  allow-multicast)
    [ $# -eq 2 ] || bad_usage "usage: $prog allow-multicast NAME I|all"
    check_name "$1"; do_allow_multicast "$1" "$2"
    ;;
  loss)
    [ $# -eq 3 ] || bad_usage "usage: $prog loss NAME I|all PERCENT"
    check_name "$1"; do_loss "$1" "$2" "$3"
    ;;
  partition)
    [ $# -eq 3 ] || bad_usage "usage: $prog partition NAME A[,B...] C[,D...]"
    check_name "$1"; do_partition "$1" "$2" "$3"
    ;;
  heal)
    [ $# -eq 1 ] || bad_usage "usage: $prog heal NAME"
    check_name "$1"; need_root "heal"; need_nft; nft_delete "$1-sw" bridge "$PART_TABLE"
    ;;
  *) bad_usage "unknown command '$cmd'" ;;
esac
