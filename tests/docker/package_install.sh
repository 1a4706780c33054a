#!/usr/bin/env bash
# package_install.sh --build-dir DIR --vendor fastdds|cyclonedds --engine SCRIPT --example DIR --work DIR
#                    [--plugin FILE]
# The Debian packages of one build tree (DESIGN §8), end to end:
#   1. cpack -G DEB in the build tree: pursuit-VENDOR and pursuit-VENDOR-dev;
#   2. their control fields: names, Provides/Conflicts/Replaces of the virtual package, Depends naming the
#      package of every shared library bin/pursuit links (its NEEDED entries, dpkg -S) and of FILE, the
#      plugin it dlopens (Cyclone's security plugins), and the -dev package's; their contents;
#   3. on the Docker engine of SCRIPT (scripts/docker-engine.sh up), in a clean debian:bookworm container:
#      `apt-get install ./pursuit-VENDOR_*.deb`, then `pursuit --version` names VENDOR, FILE exists, and
#      `pursuit sim` plays two episodes of /usr/share/pursuit/scenarios/paper.yaml and writes its results;
#      then `apt-get install ./pursuit-VENDOR-dev_*.deb cmake g++ make`, and the example program of DIR
#      (examples/solve_coalition) is built there against /usr with find_package(pursuit) and run.
# Exit 0: all good. 1: a step failed, named on stderr. 77: the engine cannot be brought up because this is
# not root (steps 1 and 2 have run, and a failure there still exits 1). 2: usage.
set -euo pipefail

usage() {
  echo "usage: package_install.sh --build-dir DIR --vendor fastdds|cyclonedds --engine SCRIPT --example DIR --work DIR [--plugin FILE]" >&2
  exit 2
}
BUILD="" VENDOR="" ENGINE="" EXAMPLE="" WORK="" PLUGIN=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) BUILD="${2:-}"; shift 2 ;;
    --vendor) VENDOR="${2:-}"; shift 2 ;;
    --engine) ENGINE="${2:-}"; shift 2 ;;
    --work) WORK="${2:-}"; shift 2 ;;
    --example) EXAMPLE="${2:-}"; shift 2 ;;
    --plugin) PLUGIN="${2:-}"; shift 2 ;;
    *) usage ;;
  esac
done
[ -d "$BUILD" ] && [ -f "$EXAMPLE/CMakeLists.txt" ] && [ -n "$WORK" ] && [ -n "$ENGINE" ] || usage
case "$VENDOR" in fastdds | cyclonedds) ;; *) usage ;; esac

fail() { echo "package_install: $*" >&2; exit 1; }
RUNTIME="pursuit-$VENDOR"
DEV="pursuit-$VENDOR-dev"
DEBS="$WORK/debs"
rm -rf "$WORK"
mkdir -p "$DEBS"

# ---- 1. the packages ------------------------------------------------------------------------------------
command -v dpkg-shlibdeps >/dev/null || fail "dpkg-shlibdeps is missing (apt-get install dpkg-dev): the Depends are computed with it"
start=$(date +%s)
if ! (cd "$BUILD" && cpack -G DEB -B "$DEBS") >"$WORK/cpack.log" 2>&1; then
  cat "$WORK/cpack.log" >&2
  fail "cpack -G DEB failed in $BUILD (log above)"
fi
rm -rf "$DEBS/_CPack_Packages"
echo "package_install: cpack took $(($(date +%s) - start)) s"
deb_of() {
  local found=("$DEBS/$1"_*.deb)
  [ ${#found[@]} -eq 1 ] && [ -f "${found[0]}" ] || fail "cpack made no single $1_*.deb in $DEBS: $(ls "$DEBS")"
  echo "${found[0]}"
}
RUNTIME_DEB=$(deb_of "$RUNTIME")
DEV_DEB=$(deb_of "$DEV")
for deb in "$RUNTIME_DEB" "$DEV_DEB"; do echo "package_install: $(basename "$deb") $(stat -c %s "$deb") bytes"; done

# ---- 2. control fields and contents ---------------------------------------------------------------------
field() { dpkg-deb -f "$1" "$2"; }
# has_relation LIST PACKAGE: LIST (a Depends-like field) names PACKAGE, with or without a version.
has_relation() { tr ',' '\n' <<<"$1" | sed -E 's/^ +//; s/[ (].*//' | grep -qx "$2"; }
check_fields() {  # deb package virtual
  local deb="$1" package="$2" virtual="$3" f
  [ "$(field "$deb" Package)" = "$package" ] || fail "$(basename "$deb"): Package is '$(field "$deb" Package)', not $package"
  for f in Provides Conflicts Replaces; do
    has_relation "$(field "$deb" $f)" "$virtual" || fail "$(basename "$deb"): $f does not name $virtual: '$(field "$deb" $f)'"
  done
}
check_fields "$RUNTIME_DEB" "$RUNTIME" pursuit
check_fields "$DEV_DEB" "$DEV" pursuit-dev
depends=$(field "$RUNTIME_DEB" Depends)
echo "package_install: $RUNTIME Depends: $depends"
# The package owning FILE, under the path given or its real one, with /usr or without (merged /usr: dpkg knows
# each file under one of them).
owner() {
  local p pkg
  for p in "$1" "$(readlink -f "$1")"; do
    for p in "$p" "/usr$p" "${p#/usr}"; do
      pkg=$(dpkg-query -S "$p" 2>/dev/null | head -n1 | sed -E 's/[:,].*//' || true)
      [ -n "$pkg" ] && { echo "$pkg"; return; }
    done
  done
}
needed=()
while read -r lib; do
  [ -n "$lib" ] || continue
  pkg=$(owner "$lib")
  [ -n "$pkg" ] || fail "no Debian package owns $lib, which $BUILD/cli/pursuit loads"
  needed+=("$pkg ($lib)")
done < <(ldd "$BUILD/cli/pursuit" | awk -v needed=" $(objdump -p "$BUILD/cli/pursuit" | awk '$1 == "NEEDED" { printf "%s ", $2 }')" \
             '/=> \// && index(needed, " " $1 " ") { print $3 }')  # what pursuit links itself, not its libraries
if [ -n "$PLUGIN" ]; then
  [ -e "$PLUGIN" ] || fail "the plugin $PLUGIN, which pursuit dlopens, does not exist"
  needed+=("$(owner "$PLUGIN") ($PLUGIN, dlopened)")
fi
# A Depends may name the owner or a virtual package the owner provides (the shlibs file of spdlog names
# libspdlog1.10-fmt9, which libspdlog1.10 provides).
satisfies() {  # satisfies DEPENDS PACKAGE
  local name
  has_relation "$1" "$2" && return 0
  for name in $(dpkg-query -W -f='${Provides}' "$2" 2>/dev/null | tr ',' '\n' | sed -E 's/^ +//; s/[ (].*//'); do
    has_relation "$1" "$name" && return 0
  done
  return 1
}
for n in "${needed[@]}"; do
  satisfies "$depends" "${n%% *}" || fail "$RUNTIME Depends lacks ${n%% *} (or what it provides), the package of ${n#* }"
done
vendor_lib=$([ "$VENDOR" = fastdds ] && echo 'libfastrtps' || echo 'libddsc')
tr ',' '\n' <<<"$depends" | grep -q "^ *$vendor_lib" || fail "$RUNTIME Depends names no $vendor_lib package: $depends"
dev_depends=$(field "$DEV_DEB" Depends)
echo "package_install: $DEV Depends: $dev_depends"
for pkg in libeigen3-dev nlohmann-json3-dev $([ "$VENDOR" = fastdds ] && echo libfastrtps-dev || echo cyclonedds-dev); do
  has_relation "$dev_depends" "$pkg" || fail "$DEV Depends lacks $pkg, which pursuitConfig.cmake finds"
done
contents() { dpkg-deb -c "$1" | awk '{ print $6 }'; }
for f in ./usr/bin/pursuit ./usr/share/pursuit/scenarios/paper.yaml ./usr/share/pursuit/config/$VENDOR/localhost.xml \
         ./usr/share/pursuit/idl/pursuit.idl; do
  contents "$RUNTIME_DEB" | grep -qx "$f" || fail "$(basename "$RUNTIME_DEB") holds no $f"
done
for f in ./usr/include/pursuit/coordinator/coalition.hpp '.*/cmake/pursuit/pursuitConfig.cmake' '.*/libpursuit_dds[.]a'; do
  contents "$DEV_DEB" | grep -qx "$f" || fail "$(basename "$DEV_DEB") holds no $f"
done
if contents "$RUNTIME_DEB" | grep -q '^./usr/include/'; then fail "$(basename "$RUNTIME_DEB") holds headers"; fi

# ---- 3. installed in a clean container ------------------------------------------------------------------
[ -f "$ENGINE" ] || fail "no Docker engine script at $ENGINE"
set +e
engine_out=$(bash "$ENGINE" up)
engine_rc=$?
set -e
if [ "$engine_rc" -eq 77 ] && [ "$(id -u)" -eq 0 ]; then
  fail "$ENGINE up exited 77 (not root) although this runs as root"
elif [ "$engine_rc" -eq 77 ]; then
  echo "package_install: SKIPPED the container step: the Docker engine needs root ($ENGINE up exited 77)" >&2
  exit 77
fi
[ "$engine_rc" -eq 0 ] || fail "$ENGINE up failed (exit $engine_rc); it must bring the engine up when run as root"
trap 'bash "$ENGINE" down >/dev/null 2>&1 || true' EXIT  # the images stay in the engine's data root
host=$(grep -E '^DOCKER_HOST=' <<<"$engine_out" | tail -n1 || true)
[ -n "$host" ] || fail "$ENGINE up printed no DOCKER_HOST=...: '$engine_out'"
export DOCKER_HOST="${host#DOCKER_HOST=}"

plugin_check=""
[ -n "$PLUGIN" ] && plugin_check="test -e '$PLUGIN' || { echo 'missing after install: $PLUGIN' >&2; exit 1; }; echo 'plugin $PLUGIN present';"
start=$(date +%s)
# The packages' files are copied from the read-only mount: apt's sandbox user (_apt) must be able to read them.
set +e
docker run --rm --network host -v "$DEBS:/pkg:ro" -v "$EXAMPLE:/example:ro" debian:bookworm bash -euc "
  cp /pkg/*.deb /tmp/ && chmod 644 /tmp/*.deb
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq /tmp/$(basename "$RUNTIME_DEB") >/tmp/apt.log 2>&1 || { cat /tmp/apt.log; exit 1; }
  echo \"installed: \$(dpkg-query -W -f='\${Package} \${Version}' $RUNTIME)\"
  echo \"version: \$(pursuit --version)\"
  $plugin_check
  pursuit sim --scenario /usr/share/pursuit/scenarios/paper.yaml --episodes 2 --out /tmp/run
  test -s /tmp/run/results.json && echo 'results.json written'
  echo '-- the -dev package and a program built against it'
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends /tmp/$(basename "$DEV_DEB") cmake g++ make \\
    >/tmp/apt-dev.log 2>&1 || { cat /tmp/apt-dev.log; exit 1; }
  cmake -S /example -B /tmp/example -DCMAKE_BUILD_TYPE=Release >/tmp/example.log 2>&1 || { cat /tmp/example.log; exit 1; }
  grep -o 'solve_coalition: pursuit .*' /tmp/example.log
  cmake --build /tmp/example >>/tmp/example.log 2>&1 || { cat /tmp/example.log; exit 1; }
  /tmp/example/solve_coalition
" >"$WORK/container.log" 2>&1
rc=$?
set -e
cat "$WORK/container.log"
[ "$rc" -eq 0 ] || fail "the container run failed (exit $rc, log above)"
echo "package_install: container run took $(($(date +%s) - start)) s"
grep -q "^installed: $RUNTIME " "$WORK/container.log" || fail "dpkg does not list $RUNTIME as installed in the container"
grep -Eq "^version: pursuit [0-9.]+ \($VENDOR " "$WORK/container.log" || fail "pursuit --version in the container does not name $VENDOR"
grep -q "^results.json written" "$WORK/container.log" || fail "pursuit sim wrote no results.json in the container"
grep -q "Table 1" "$WORK/container.log" || fail "pursuit sim printed no Table 1 in the container"
grep -q "^solve_coalition: pursuit .* from /usr/lib/cmake/pursuit" "$WORK/container.log" ||
  fail "examples/solve_coalition did not find the pursuit package of $DEV in the container"
grep -qF "agreement: 10 pursuers decided in round 0: evader 0: 0 2 4 8 | evader 1: 3 6 7 9 | TSD 0.440907" "$WORK/container.log" ||
  fail "examples/solve_coalition built against $DEV did not print the worked example's agreed coalition"
grep -Eq "^dds: $VENDOR " "$WORK/container.log" || fail "examples/solve_coalition built against $DEV does not name $VENDOR"
echo "package_install: $RUNTIME installs and runs in a clean debian:bookworm; a program builds against $DEV there"
