# Shared by the goal scripts (bench/drift_goals.sh, bench/thermal_goal.sh): their arguments and a
# run on a simulator of its own. Sourced, not run.

# bench_args SCRIPT DEFAULT_SPEED "$@": --rig PATH (required), --seed N (1), --speed X, --work
# DIR (a new temporary one); sets rig, seed, speed and work, and makes work. Options of the script's
# own, named in bench_options (space-separated), land in bench_extra[OPTION].
bench_args() {
  local script="$1"
  speed="$2"
  shift 2
  rig="" seed=1 work=""
  declare -gA bench_extra=()
  while (($#)); do
    case "$1" in
      --rig) rig="$(realpath "$2")"; shift 2 ;;
      --seed) seed="$2"; shift 2 ;;
      --speed) speed="$2"; shift 2 ;;
      --work) work="$2"; shift 2 ;;
      *)
        if [[ " ${bench_options:-} " == *" $1 "* ]] && (($# > 1)); then
          bench_extra["$1"]="$2"
          shift 2
        else
          echo "$script: unknown argument '$1'" >&2
          exit 2
        fi ;;
    esac
  done
  [[ -n "$rig" ]] || { echo "$script: --rig PATH to a built rig" >&2; exit 2; }
  work="${work:-$(mktemp -d)}"
  mkdir -p "$work"
}

# bench_run DB PROCEDURE [rig global options...] [-- rig sim options...]: the procedure run into
# DB on a simulator of its own (port 0, its address read from its first line, stopped by its
# pid) at the script's --speed and --seed.
bench_run() {
  local db="$1" procedure="$2"
  shift 2
  local global=()
  while (($#)) && [[ "$1" != "--" ]]; do
    global+=("$1")
    shift
  done
  (($#)) && shift
  coproc SIM { exec "$rig" "${global[@]}" sim --port 0 --speed "$speed" --seed "$seed" "$@"; }
  local line
  read -r line <&"${SIM[0]}"
  "$rig" --db "$db" "${global[@]}" --endpoint "${line#listening }" run "$procedure" --yes \
    --time-scale "$speed" >/dev/null 2>&1
  kill "$SIM_PID"
  wait "$SIM_PID" 2>/dev/null || true
}
