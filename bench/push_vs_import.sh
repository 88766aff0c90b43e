#!/usr/bin/env bash
# Issue 16's figure: `rig push` of a session of N imported readings to a central PostgreSQL,
# beside `rig import` of the same readings into the rig's SQLite file, in one run. Prints a
# Markdown table (medians of --runs runs).
#
#   bench/push_vs_import.sh --rig build/bin/rig [--size 100000] [--runs 5] [--work DIR] [--seed 13]
#
# Per run: `rig import` of the CSV into a new SQLite file (timed), `rig fit` of it (so the push
# carries a fit, as a real one does), then `rig push` into a new central database that holds
# one small session already (so its schema exists, as a lab's does; timed), and the same push
# again (timed: a no-op by content hash).
# The server is a throwaway cluster in --work (initdb and pg_ctl, as the `postgres` user when
# run as root), on a Unix socket, with fsync on as a lab's server would have it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rig="" size=100000 runs=5 work="" seed=13
while (($#)); do
  case "$1" in
    --rig) rig="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    *) echo "push_vs_import.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$rig" ] || { echo "push_vs_import.sh: --rig PATH to a built rig" >&2; exit 2; }
rig="$(realpath "$rig")"
work="${work:-$(mktemp -d)}"
mkdir -p "$work"
work="$(realpath "$work")"
bin="$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)"
as_server=()
if [ "$(id -u)" -eq 0 ]; then as_server=(runuser -u postgres --); chown postgres "$work"; fi

csv="$work/readings-$size.csv"
small="$work/small.db"
rm -f "$small" "$small-wal" "$small-shm"
"$rig" --db "$small" import "$here/../examples/paper-table1.csv" >/dev/null 2>&1
"$here/../scripts/install-packages" python3-numpy  # gen_readings.py, as store_vs_numpy.sh
[ -s "$csv" ] || /usr/bin/python3 "$here/store_vs_numpy/gen_readings.py" --n "$size" --seed "$seed" --out "$csv"

rm -rf "$work/pg"
"${as_server[@]}" "$bin/initdb" -D "$work/pg" -A trust -U rig -E UTF8 >/dev/null
"${as_server[@]}" "$bin/pg_ctl" -D "$work/pg" -l "$work/pg.log" -w \
  -o "-c listen_addresses='' -k $work" start >/dev/null
trap '"${as_server[@]}" "$bin/pg_ctl" -D "$work/pg" -m fast -w stop >/dev/null' EXIT
url() { echo "postgresql://rig@/$1?host=$work"; }

ms() { local t0 t1; t0=$(date +%s%N); "$@" >/dev/null 2>>"$work/stderr"; t1=$(date +%s%N); echo $(((t1 - t0) / 1000000)); }
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

: >"$work/import.ms"; : >"$work/push.ms"; : >"$work/again.ms"
for run in $(seq "$runs"); do
  db="$work/run$run.db"
  rm -f "$db" "$db-wal" "$db-shm"
  ms "$rig" --db "$db" import "$csv" >>"$work/import.ms"
  "$rig" --db "$db" fit 1 >/dev/null
  psql "$(url postgres)" -qAtc "DROP DATABASE IF EXISTS central$run" -c "CREATE DATABASE central$run" >/dev/null
  "$rig" --db "$small" push --to "$(url "central$run")" >/dev/null 2>&1
  ms "$rig" --db "$db" push --to "$(url "central$run")" >>"$work/push.ms"
  ms "$rig" --db "$db" push --to "$(url "central$run")" >>"$work/again.ms"
  [ "$(psql "$(url "central$run")" -qAtc "SELECT sum(count) FROM reading_blocks")" = "$((size + 8))" ] ||
    { echo "push_vs_import.sh: the central store lacks readings" >&2; exit 1; }
done
import=$(median <"$work/import.ms") push=$(median <"$work/push.ms") again=$(median <"$work/again.ms")
echo "| $size readings, median of $runs | ms |"
echo "|---|---|"
echo "| rig import into SQLite | $import |"
echo "| rig push to PostgreSQL (new session) | $push |"
echo "| rig push again (unchanged, a no-op) | $again |"
echo "| push / import | $(awk -v p="$push" -v i="$import" 'BEGIN { printf "%.2f", p / i }') |"
