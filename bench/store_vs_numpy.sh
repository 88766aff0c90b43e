#!/usr/bin/env bash
# Issue 13's comparison: rig's store and fit beside what a lab engineer would script instead,
# on the same simulated readings, in one run. Prints Markdown tables (medians of --runs runs).
#
#   bench/store_vs_numpy.sh --rig build/bin/rig [--sizes "100000 1000000"] [--runs 3]
#                           [--work DIR] [--seed 13]
#
# Per size and run, each from a fresh copy of a database rig made (a 9-row import):
#   import        `rig import FILE.csv`  vs  python3 csv + sqlite3 executemany into rig's schema
#                 (bench/store_vs_numpy/py_import.py; checked to store the same steps)
#   import + fit  `rig import` + `rig fit ID` (defaults: affine, l2)  vs  numpy.loadtxt + lstsq
#                 of the affine model with per-reading before/after errors (np_fit.py)
#   fit peak RSS  of `rig fit` vs of np_fit.py
#   and: the sqlite3 shell's `.import` of the same CSV into a plain typed table (the import
#   floor), the database growth of one stored fit (file size after a WAL checkpoint, before
#   and after `rig fit`), `rig show ID` and `rig sessions` time and peak RSS.
# Wall time from date +%s%N around each command, peak RSS from /usr/bin/time -f %M. Run it on
# an otherwise idle machine. The commands' output, the CSVs and the results are kept in --work.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
helpers="$here/store_vs_numpy"
rig="" sizes="100000 1000000" runs=3 work="" seed=13

usage() {
  awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"
  exit "${1:-0}"
}
while (($#)); do
  case "$1" in
    --rig) rig="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    -h|--help) usage 0 ;;
    *) echo "store_vs_numpy.sh: unknown argument '$1'" >&2; usage 2 >&2 ;;
  esac
done
[ -n "$rig" ] || { echo "store_vs_numpy.sh: --rig PATH is required" >&2; exit 2; }
[ -x "$rig" ] || { echo "store_vs_numpy.sh: $rig is not an executable" >&2; exit 2; }
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "store_vs_numpy.sh: --runs must be >= 1" >&2; exit 2; }
rig="$(cd "$(dirname "$rig")" && pwd)/$(basename "$rig")"
if [ -z "$work" ]; then work="$(mktemp -d)"; fi
mkdir -p "$work"
work="$(cd "$work" && pwd)"

"$repo/scripts/install-packages" python3-numpy sqlite3 time
py=/usr/bin/python3  # Debian's, with python3-numpy (a pyenv python3 on PATH may have none)

failures=0
results="$work/results.tsv"
: >"$results"
log="$work/log"
: >"$log"

record() { printf '%s\t%s\t%s\t%s\n' "$size" "$run" "$1" "$2" >>"$results"; }

# measure NAME CMD...: runs CMD (stdout to $work/NAME.out, stderr to $work/NAME.err) and
# records NAME_s (wall seconds) and NAME_kib (peak RSS). A command that fails is reported (on
# stderr, and in the table with its last line of stderr) and returns 1; the benchmark goes on.
measure() {
  local name="$1"; shift
  local start end load
  read -r load _ </proc/loadavg  # other work on the machine shows here, and in the report
  record load1 "$load"
  start=$(date +%s%N)
  if ! /usr/bin/time -o "$work/$name.rss" -f '%M' "$@" >"$work/$name.out" 2>"$work/$name.err"; then
    echo "store_vs_numpy.sh: failed ($name, $size readings, run $run): $*" >&2
    tail -n 5 "$work/$name.err" >&2
    local why
    why="$(tail -n 1 "$work/$name.err")"
    [ -n "$why" ] || why="$(head -n 1 "$work/$name.rss")"  # e.g. terminated by signal 9
    record "info_${name}_failed" "$(printf '%s' "$why" | tr '\t|' '  ' | cut -c1-200)"
    failures=$((failures + 1))
    return 1
  fi
  end=$(date +%s%N)
  local seconds kib
  seconds="$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.6f", (b - a) / 1e9 }')"
  kib="$(tail -n 1 "$work/$name.rss")"
  record "${name}_s" "$seconds"
  record "${name}_kib" "$kib"
  printf '  %-14s %8.2f s %8d KiB  (load %s)\n' "$name" "$seconds" "$kib" "$load" >>"$log"
}

# The schema comes from rig itself: a 9-row import into an empty file, checkpointed.
template="$work/template.db"
rm -f "$template" "$template-wal" "$template-shm"
"$py" "$helpers/gen_readings.py" --n 9 --seed "$seed" --out "$work/small.csv"
"$rig" import "$work/small.csv" --db "$template" >/dev/null 2>&1
"$py" "$helpers/dbtool.py" size "$template" >/dev/null

fresh() { rm -f "$1" "$1-wal" "$1-shm"; cp "$template" "$1"; }

for size in $sizes; do
  csv="$work/readings-$size-seed$seed.csv"
  [ -s "$csv" ] || "$py" "$helpers/gen_readings.py" --n "$size" --seed "$seed" --out "$csv"
  echo "$size readings ($runs runs)" >>"$log"
  for run in $(seq 1 "$runs"); do
    echo " run $run" >>"$log"
    db="$work/rig.db" pydb="$work/py.db" plain="$work/plain.db"

    fresh "$db"
    id=""
    if measure rig_import "$rig" import "$csv" --db "$db"; then
      id="$(tail -n 1 "$work/rig_import.out")"
      before="$("$py" "$helpers/dbtool.py" size "$db")"
      if measure rig_fit "$rig" fit "$id" --db "$db"; then
        after="$("$py" "$helpers/dbtool.py" size "$db")"
        record fit_bytes "$((after - before))"
        record info_rig_after_rms_nT "$("$py" "$helpers/dbtool.py" fit-rms "$db" "$id")"
      fi
      measure rig_show "$rig" show "$id" --db "$db" || true
      measure rig_sessions "$rig" sessions --db "$db" || true
    fi

    fresh "$pydb"
    if measure py_import "$py" "$helpers/py_import.py" "$csv" "$pydb" && [ -n "$id" ]; then
      pyid="$(tail -n 1 "$work/py_import.out")"
      if "$py" "$helpers/dbtool.py" same-steps "$db" "$id" "$pydb" "$pyid"; then
        record info_same_steps "the same steps as rig's"
      else
        record info_same_steps "DIFFERENT steps from rig's (a bug in py_import.py?)"
      fi
    fi
    if measure np_fit "$py" "$helpers/np_fit.py" "$csv"; then
      record info_np_after_rms_nT "$(awk '{ print $6; exit }' "$work/np_fit.out")"
    fi

    rm -f "$plain"
    sqlite3 "$plain" "CREATE TABLE readings (label TEXT, reading_set TEXT, phi_deg REAL,
      gamma_deg REAL, theta_deg REAL, ref_x REAL, ref_y REAL, ref_z REAL, meas_x REAL,
      meas_y REAL, meas_z REAL)"
    measure sqlite_import sqlite3 "$plain" ".import --csv --skip 1 \"$csv\" readings" || true

    rm -f "$db" "$db-wal" "$db-shm" "$pydb" "$pydb-wal" "$pydb-shm" "$plain"
  done
done

"$py" "$helpers/report.py" "$results"
if ((failures)); then
  echo "store_vs_numpy.sh: $failures commands failed (above, and in the table);" \
    "their output is in $work" >&2
  exit 1
fi
