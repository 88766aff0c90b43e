#!/usr/bin/env bash
# How v5.db and the JSON beside it were made: by rig at schema v5 (commit 97bbee9, the last
# before schema v6), so that the migration is tested on a database that rig itself wrote.
#
#   tests/data/schema-v5/make.sh PATH/TO/v5/rig
#
# Session 1: the paper's table 1 imported (steps) and fitted (a compact fit, schema v5).
# Session 2: a whole simulated run of the paper's procedure (steps, samples, events), fitted.
# The JSON files are what that rig printed for them; the test compares today's rig with them.
set -euo pipefail
rig="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(dirname "$here")"
db="$here/v5.db"
rm -f "$db" "$db-wal" "$db-shm"
"$rig" --db "$db" import "$data/paper-table1.csv" --sensor FVM-400 --notes "schema v5 fixture"
"$rig" --db "$db" fit 1 >/dev/null
"$rig" --db "$db" demo --speed 400 --seed 5 >/dev/null
"$rig" --db "$db" --json sessions >"$here/sessions.json"
for id in 1 2; do
  "$rig" --db "$db" --json show "$id" >"$here/show-$id.json"
  "$rig" --db "$db" --json report "$id" >"$here/report-$id.json"
done
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$db-wal" "$db-shm"
