#!/usr/bin/env bash
# How v14.db was made: by rig at schema v14 (main before the chamber's temperature per step,
# issue 31), so that the migration to v15 (step_chamber) is tested on a database rig itself
# wrote, with steps and samples taken by a run.
#
#   tests/data/schema-v14/make.sh PATH/TO/v14/rig
#
# Session 1: procedures/examples/quick6.toml run on `rig sim` (seed 1, --speed 50).
set -euo pipefail
rig="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
db="$here/v14.db"
rm -f "$db" "$db-wal" "$db-shm"
coproc SIM { exec "$rig" sim --port 0 --speed 50 --seed 1; }
read -r line <&"${SIM[0]}"
"$rig" --db "$db" --endpoint "${line#listening }" run "$here/../../../procedures/examples/quick6.toml" \
  --yes --time-scale 50 --sensor FVM-400 >/dev/null 2>&1
kill "$SIM_PID"
wait "$SIM_PID" 2>/dev/null || true
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$db-wal" "$db-shm"
