#!/usr/bin/env bash
# How v10.db was made: by rig at schema v10 (main before issue 28, the last before schema v11),
# so that the migration to v11 (reference_samples) is tested on a database rig itself wrote.
#
#   tests/data/schema-v10/make.sh PATH/TO/v10/rig
#
# Session 1: the paper's table 1 imported and fitted.
set -euo pipefail
rig="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(dirname "$here")"
db="$here/v10.db"
rm -f "$db" "$db-wal" "$db-shm"
"$rig" --db "$db" import "$data/paper-table1.csv" --sensor FVM-400 --notes "schema v10 fixture"
"$rig" --db "$db" fit 1 >/dev/null
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$db-wal" "$db-shm"
