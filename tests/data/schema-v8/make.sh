#!/usr/bin/env bash
# How v8.db was made: by rig at schema v8 (commit b1bb6b6, the last before schema v9), so that
# the migration to v9 is tested on imported reading blocks that rig itself wrote.
#
#   tests/data/schema-v8/make.sh PATH/TO/v8/rig
#
# Session 1: the paper's table 1 imported (one block of 8 readings) and fitted.
# Session 2: 2500 seeded readings (bench/store_vs_numpy/gen_readings.py --seed 21; three
# blocks), imported and fitted. readings-2500.csv is kept beside it: the test imports it again
# and compares the readings bit for bit.
set -euo pipefail
rig="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(dirname "$here")"
db="$here/v8.db"
rm -f "$db" "$db-wal" "$db-shm"
/usr/bin/python3 "$here/../../../bench/store_vs_numpy/gen_readings.py" --n 2500 --seed 21 \
  --out "$here/readings-2500.csv"
"$rig" --db "$db" import "$data/paper-table1.csv" --sensor FVM-400 --notes "schema v8 fixture"
"$rig" --db "$db" fit 1 >/dev/null
"$rig" --db "$db" import "$here/readings-2500.csv" --sensor FVM-400
"$rig" --db "$db" fit 2 >/dev/null
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$db-wal" "$db-shm"
