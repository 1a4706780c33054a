#!/usr/bin/env bash
# Type discovery from the wire (tests/typeinfo/CMakeLists.txt): a `pursuit launch` of WORLD_VENDOR's build in a
# private network namespace, watched by READER (pursuit_typeinfo of READER_VENDOR's API, which links none of
# our generated code); check_typeinfo.py asserts what it discovered and decoded of the 7 topics, against
# idl/pursuit.idl and the paper scenario.
# usage: run_typeinfo.sh --exe PURSUIT --reader PURSUIT_TYPEINFO --reader-vendor V --world-vendor W
# Exit 77 (ctest: skipped) when this machine cannot create a network namespace.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="" reader="" reader_vendor="" world_vendor=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --reader) reader="$2"; shift 2 ;;
    --reader-vendor) reader_vendor="$2"; shift 2 ;;
    --world-vendor) world_vendor="$2"; shift 2 ;;
    *) echo "run_typeinfo.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "run_typeinfo.sh: --exe '$exe' is not an executable" >&2; exit 2; }
[ -x "$reader" ] || { echo "run_typeinfo.sh: --reader '$reader' is not an executable (build the other vendor's tree first)" >&2; exit 2; }
script=run_typeinfo.sh
case_name="$reader_vendor reading a $world_vendor run"
work="$(mktemp -d "${TMPDIR:-/tmp}/pursuit-typeinfo.XXXXXX")"
ns="pursuit-ti-$$-$RANDOM"
limit=150
fail_log="$work/launch.err"
# shellcheck source=../integration/harness.sh
source "$root/tests/integration/harness.sh"

# A run far longer than the reader needs: stopped with the namespace when this script ends.
( on "$exe" --log-level warn launch --scenario "$root/scenarios/paper.yaml" --episodes 100000 --domain 11 \
    --out "$work/out" --timeout 140 > "$work/launch.txt" 2> "$work/launch.err" ) &
# The reader waits for the writers itself (its --timeout is the deadline): a minute for the same vendor (1-2 s
# here), 20 s across vendors, where it must end with only the type names (a 2-core host needs under 5 s).
seconds=60
[ "$reader_vendor" != "$world_vendor" ] && seconds=20
status=0
( on "$reader" --domain 11 --timeout "$seconds" --second pursuit/world/state ) > "$work/reader.out" 2> "$work/reader.err" || status=$?
cat "$work/reader.out"
[ -s "$work/reader.err" ] && sed 's/^/  reader stderr: /' "$work/reader.err"
python3 "$here/check_typeinfo.py" --idl "$root/idl/pursuit.idl" --status "$status" --out "$work/reader.out" \
  --err "$work/reader.err" --reader-vendor "$reader_vendor" --world-vendor "$world_vendor" \
  || fail "the reader's report is not what a $case_name must give"
echo "run_typeinfo.sh: $case_name passed"
