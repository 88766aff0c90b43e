#!/usr/bin/env bash
# How v12.db was made: by rig at schema v12 (main before the fits' summaries, the last before
# schema v13), so that the migration to v13 (fit_summaries) is tested on a database rig itself
# wrote: the page of a fit stored without a summary still renders it.
#
#   tests/data/schema-v12/make.sh PATH/TO/v12/rig
#
# Session 1: the paper's table 1 imported and fitted.
set -euo pipefail
rig="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(dirname "$here")"
db="$here/v12.db"
rm -f "$db" "$db-wal" "$db-shm"
"$rig" --db "$db" import "$data/paper-table1.csv" --sensor FVM-400 --notes "schema v12 fixture"
"$rig" --db "$db" fit 1 >/dev/null
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$db-wal" "$db-shm"
