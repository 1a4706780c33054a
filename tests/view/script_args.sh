# The arguments of the view's test scripts (sourced): `--exe PURSUIT` (required), `--other OTHER_PURSUIT`
# (the world and agents run from it) and `--artifacts DIR`, each only where the script takes it. Sets exe,
# other, artifacts and runner (the executable of the world and agents); a wrong argument exits 2.
# usage: script_args NAME "exe other artifacts" "$@"
script_args() {
  local name="$1" takes=" $2 "
  shift 2
  exe="" other="" artifacts=""
  while [ $# -gt 0 ]; do
    local option="${1#--}"
    case "$takes" in
      *" $option "*) [ $# -ge 2 ] || { echo "$name: $1 needs a value" >&2; exit 2; }
                     printf -v "$option" '%s' "$2"; shift 2 ;;
      *) echo "$name: unknown argument $1" >&2; exit 2 ;;
    esac
  done
  [ -n "$exe" ] || { echo "$name: --exe PURSUIT is required" >&2; exit 2; }
  runner="${other:-$exe}"
}
