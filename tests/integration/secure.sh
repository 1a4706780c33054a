#!/usr/bin/env bash
# Integration test of DDS Security (docs/security.md), in a private network namespace, with certificates made
# at test time by scripts/make-certs.sh into a temporary folder.
#   --case run       a secure `pursuit launch` gives the digests of `pursuit sim`, while on the same domain an
#                    uncertified intruder and one certified by a foreign CA (whose own permissions let it
#                    publish world states) forge states and intents: both receive no sample and move nobody;
#                    a certified viewer gets the map meanwhile (the isolation is not a matter of timing).
#   --case refusals  an agent's certificate may not publish pursuit/world/state (DDS refuses the writer); an
#                    expired and a foreign-CA certificate, and a folder missing a file, are refused at start-up
#                    with exit 2 and a message naming the file; a secure launch that mixes vendors (--other) is
#                    refused with exit 2 before anything starts.
# usage: secure.sh --exe PURSUIT --intruder PURSUIT_INTRUDER [--other OTHER_PURSUIT] --case run|refusals
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace (not root, no iproute2).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="" intruder="" other="" case=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --intruder) intruder="$2"; shift 2 ;;
    --other) other="$2"; shift 2 ;;
    --case) case="$2"; shift 2 ;;
    *) echo "secure.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "secure.sh: --exe '$exe' is not an executable" >&2; exit 2; }
[ -x "$intruder" ] || { echo "secure.sh: --intruder '$intruder' is not an executable" >&2; exit 2; }
command -v openssl > /dev/null || { echo "secure.sh: openssl is not installed: skipped" >&2; exit 77; }
scenario="$root/scenarios/paper.yaml"
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-secure-$case.XXXXXX")"
ns="pursuit-sec-$$-$RANDOM"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if ! ip netns add "$ns" 2>/dev/null; then
  echo "secure.sh: cannot create a network namespace (needs root and iproute2): skipped" >&2
  exit 77
fi
ip netns exec "$ns" ip link set lo up
in_ns() {  # every DDS process stays in the namespace, under a watchdog
  local limit=$1
  shift
  timeout -k 5 "$limit" ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}
# The same in the background: `( in_ns_exec ... ) &` makes $! the watchdog's pid, which passes a SIGTERM on.
in_ns_exec() {
  local limit=$1
  shift
  exec timeout -k 5 "$limit" ip netns exec "$ns" env FASTRTPS_DEFAULT_PROFILES_FILE="$root/config/fastdds/localhost.xml" \
    CYCLONEDDS_URI="file://$root/config/cyclonedds/localhost.xml" "$@"
}
fail() { echo "secure.sh $case: FAILED: $*" >&2; exit 1; }
# expect_refusal STATUS PATTERN FILE WHAT: the command ended with STATUS and FILE holds PATTERN.
expect_refusal() {
  local got=$1 want=$2 pattern=$3 file=$4 what=$5
  [ "$got" -eq "$want" ] || { cat "$file" >&2; fail "$what: exit $got, expected $want"; }
  grep -q -- "$pattern" "$file" || { cat "$file" >&2; fail "$what: no '$pattern' in the message"; }
  echo "ok: $what: $(grep -m1 -- "$pattern" "$file")"
}

case "$case" in
  run)
    "$root/scripts/make-certs.sh" --out "$work/certs" > /dev/null
    "$root/scripts/make-certs.sh" --out "$work/foreign" --agents 0 > /dev/null  # another identity CA
    "$exe" sim --scenario "$scenario" --episodes 2 --out "$work/sim" > /dev/null
    ( in_ns_exec 200 "$intruder" --domain 9 --seconds 180 ) > "$work/plain-intruder.txt" 2>&1 & pids+=($!)
    ( in_ns_exec 200 "$intruder" --domain 9 --seconds 180 --secure "$work/foreign" --identity world ) \
      > "$work/foreign-intruder.txt" 2>&1 & pids+=($!)
    ( in_ns_exec 100 "$exe" view --domain 9 --secure "$work/certs" --once --timeout 90 ) > "$work/view.txt" 2>&1 & view=$!
    status=0
    in_ns 200 "$exe" --log-level warn launch --scenario "$scenario" --episodes 2 --domain 9 --out "$work/dds" \
      --timeout 150 --secure "$work/certs" > "$work/launch.txt" 2> "$work/launch.err" || status=$?
    [ "$status" -eq 0 ] || { tail -n 30 "$work/launch.err" >&2; fail "secure launch exited with $status"; }
    view_status=0
    wait "$view" || view_status=$?
    for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" || true; done
    pids=()
    python3 - "$work/sim/results.json" "$work/dds/results.json" <<'PY'
import json, sys
sim, dds = (json.load(open(p)) for p in sys.argv[1:3])
# launch exits 0 when agents died during the run; then the run is not the one sim played.
if dds["lost"]:
    sys.exit("agents lost during the secure run (launch exited 0 with them in results.json lost[]), so its "
             f"digests cannot be those of pursuit sim: {dds['lost']}")
a = [e["digest"] for e in sim["episodes"]]
b = [e["digest"] for e in dds["episodes"]]
print("sim digests:   ", a)
print("secure digests:", b)
if a != b:
    sys.exit("trajectory digests differ between pursuit sim and the secure DDS run")
print("epochs (rounds, agreement_us):", [(e["rounds"], e["agreement_us"]) for e in dds["epochs"]])
PY
    echo "ok: the secure run gives the digests of sim"
    [ "$view_status" -eq 0 ] && grep -q '^map ' "$work/view.txt" ||
      { cat "$work/view.txt" >&2; fail "the certified viewer got no map (exit $view_status)"; }
    echo "ok: a certified viewer received the map: $(grep -m1 '^map ' "$work/view.txt")"
    for who in plain foreign; do
      line="$(grep 'pursuit_intruder:' "$work/$who-intruder.txt" || true)"
      [[ "$line" =~ received\ 0\ samples,\ sent\ [1-9] ]] || { cat "$work/$who-intruder.txt" >&2; fail "$who intruder: $line"; }
      echo "ok: the $who intruder received no sample and moved nobody ($line)"
    done
    ;;
  refusals)
    "$root/scripts/make-certs.sh" --out "$work/certs" --expired agent-9 > /dev/null
    "$root/scripts/make-certs.sh" --out "$work/foreign" --agents 1 > /dev/null
    s=0; in_ns 60 "$intruder" --domain 9 --seconds 5 --secure "$work/certs" --identity agent-0 > "$work/out" 2>&1 || s=$?
    expect_refusal "$s" 3 "refused: .*writer on pursuit/world/state" "$work/out" "agent-0's certificate publishing pursuit/world/state"
    grep -q "refused: .*the permissions do not let this identity publish it" "$work/out" || fail "the refusal does not say that the permissions forbid it"
    agent=(agent --role pursuer --scenario "$scenario" --domain 9 --startup-ms 2000)
    s=0; in_ns 30 "$exe" "${agent[@]}" --id 9 --secure "$work/certs" > "$work/out" 2>&1 || s=$?
    expect_refusal "$s" 2 "agent-9/cert.pem expired on 2020-02-01" "$work/out" "an expired certificate"
    cp -r "$work/certs" "$work/mixed"
    cp "$work/foreign/agent-1/"*.pem "$work/mixed/agent-1/"
    s=0; in_ns 30 "$exe" "${agent[@]}" --id 1 --secure "$work/mixed" > "$work/out" 2>&1 || s=$?
    expect_refusal "$s" 2 "agent-1/cert.pem is not signed by the identity CA" "$work/out" "a foreign-CA certificate"
    cp -r "$work/certs" "$work/partial"
    rm "$work/partial/governance.p7s"
    s=0; in_ns 30 "$exe" world --scenario "$scenario" --domain 9 --secure "$work/partial" > "$work/out" 2>&1 || s=$?
    expect_refusal "$s" 2 "missing $work/partial/governance.p7s" "$work/out" "a folder missing a file"
    s=0; in_ns 30 "$exe" "${agent[@]}" --id auto --secure "$work/certs" > "$work/out" 2>&1 || s=$?
    expect_refusal "$s" 2 "needs a fixed --id" "$work/out" "--secure with --id auto"
    if [ -n "$other" ] && [ -x "$other" ]; then
      s=0; in_ns 30 "$exe" launch --scenario "$scenario" --domain 9 --out "$work/mix" --timeout 20 \
        --secure "$work/certs" --agent-exe "odd=$other" > "$work/out" 2>&1 || s=$?
      expect_refusal "$s" 2 "cannot mix DDS vendors" "$work/out" "a secure launch that mixes vendors"
      ! grep -q "agents started" "$work/out" || fail "the mixed secure launch started processes"
      [ ! -e "$work/mix" ] || fail "the mixed secure launch started the world"
    else
      echo "secure.sh: no --other build: the mixed-vendor refusal is not checked" >&2
    fi
    ;;
  *)
    echo "secure.sh: --case run|refusals" >&2; exit 2 ;;
esac
echo "secure.sh: $case passed"
