#!/usr/bin/env bash
# Import + fit against the numpy script, in turn (issue 25): for each round, each rig binary
# given runs `rig import FILE` into a new database then `rig fit 1` (default options), then
# the numpy script runs once, so that every figure of a round shares the machine's load of
# those minutes. One line per process: wall, user, system (s) and peak RSS (KiB), from
# /usr/bin/time. Summarise with the medians of the rounds.
#
#   bench/store_vs_numpy_alternate.sh --csv r1000000.csv --rounds 3 --work DIR \
#       /tmp/rig-before/rig build/bin/rig
set -euo pipefail

csv="" rounds=3 work="" python=${PYTHON:-/usr/bin/python3}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --csv) csv=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --) shift; break ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[[ -n "$csv" && -n "$work" && $# -gt 0 ]] || {
  echo "usage: $0 --csv FILE --rounds N --work DIR RIG..." >&2
  exit 2
}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
measure() {  # label, command...: one line "label wall user sys maxrss_kib"
  local label=$1
  shift
  /usr/bin/time -f "$label %e %U %S %M" -o "$work/time.txt" "$@" >/dev/null
  cat "$work/time.txt"
}
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $csv"
echo "# round what wall_s user_s sys_s maxrss_kib"
for ((r = 1; r <= rounds; ++r)); do
  i=0
  for rig in "$@"; do
    i=$((i + 1))
    rm -f "$work"/a.db*
    measure "$r rig$i-import" "$rig" --db "$work/a.db" import "$csv"
    measure "$r rig$i-fit" "$rig" --db "$work/a.db" fit 1
  done
  measure "$r numpy" "$python" "$here/store_vs_numpy/np_fit.py" "$csv"
  echo "# load $(cut -d' ' -f1-3 /proc/loadavg)"
done
rm -f "$work"/a.db* "$work/time.txt"
