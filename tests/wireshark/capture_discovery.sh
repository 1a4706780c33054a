#!/usr/bin/env bash
# The run's discovery data as Wireshark sees it (docs/inspect.md): tshark captures lo of a private network
# namespace while `pursuit launch` plays two episodes over UDP only (Fast DDS: tests/integration/fastdds-udp.xml,
# Cyclone DDS: config/cyclonedds/localhost.xml, through harness.sh's `on`), then the RTPS dissector's fields of
# the SEDP publications must name every topic of idl/pursuit.idl with its type, with the topic's QoS, and the
# type description this vendor announces (Fast DDS: PID_TYPE_IDV1 0x0069; Cyclone DDS: PID_TYPE_INFORMATION
# 0x0075).
# usage: capture_discovery.sh --exe PURSUIT --vendor fastdds|cyclonedds
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="" vendor=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --vendor) vendor="$2"; shift 2 ;;
    *) echo "capture_discovery.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "capture_discovery.sh: --exe '$exe' is not an executable" >&2; exit 2; }
case "$vendor" in fastdds|cyclonedds) ;; *) echo "capture_discovery.sh: --vendor '$vendor': fastdds or cyclonedds" >&2; exit 2 ;; esac
command -v tshark > /dev/null || { echo "capture_discovery.sh: tshark is not installed (apt-get install tshark)" >&2; exit 1; }
script=capture_discovery.sh
case_name="wireshark_discovery ($vendor)"
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-wireshark.XXXXXX")"
ns="pursuit-ws-$$-$RANDOM"
limit=150
fail_log="$work/launch.err"
# shellcheck source=../integration/harness.sh
source "$root/tests/integration/harness.sh"

capture="$work/run.pcapng"
ip netns exec "$ns" tshark -i lo -q -w "$capture" 2> "$work/tshark.err" &
tshark_pid=$!
capturing() { grep -q "Capturing on" "$work/tshark.err"; }
wait_until 30 capturing || fail "tshark did not start capturing: $(cat "$work/tshark.err")"
( on "$exe" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 2 --domain 13 \
    --out "$work/out" --timeout 100 > "$work/launch.txt" 2> "$work/launch.err" ) || fail "pursuit launch failed"
kill -INT "$tshark_pid"
wait "$tshark_pid" || true
[ -s "$capture" ] || fail "tshark wrote no capture"
check "captured $(stat -c %s "$capture") bytes"

# SEDP publications (writer entity 0x000003c2), dissected submessage by submessage (vendors pack several in
# one packet): check_discovery.py reads their parameter lists.
tshark -r "$capture" -Y 'rtps.sm.wrEntityId == 0x000003c2 && rtps.param.topicName' -T json --no-duplicate-keys \
  -J rtps > "$work/publications.json" 2> "$work/tshark-read.err" \
  || fail "tshark could not read the capture: $(cat "$work/tshark-read.err")"
python3 "$here/check_discovery.py" "$root/idl/pursuit.idl" "$work/publications.json" "$vendor" \
  || fail "the discovery data does not show the run's topics as they are"
echo "capture_discovery.sh: $case_name passed"
