#!/usr/bin/env bash
# Issue 31's goal, side by side in one run: a sensor with an offset tempco of 2 nT/C and a scale
# tempco of 30 ppm/C (bench/thermal_goal_truth.toml) on `rig sim`'s chamber (the shipped
# profile's: 2 C/min, lags 120 s air and 300 s sensor), calibrated at -20, 20 and 60 C and fitted
# with --thermal linear; a session at 40 C held out. Prints the 40 C session's total-field error
# after each calibration (rig fit --test-session), for docs/benchmarks.md:
#   thermal (-20, 20, 60 C)      the goal: within 1.1x of the oracle
#   oracle (a fit at 40 C)       the 40 C session's own fit: in-sample and leave-one-out
#   20 C only                    a calibration at one temperature, off by what it is
#   thermal scalar               the same points, the scalar model's thermal form (|B_lab| only)
#
#   bench/thermal_goal.sh --rig BUILD/bin/rig [--seed 1] [--speed 200] [--work DIR]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=bench/lib.sh
source "$here/lib.sh"
bench_args thermal_goal.sh 200 "$@"
db="$work/thermal.db"
rm -f "$db" "$db-wal" "$db-shm"

# run POINTS: one session at those temperature points, on its own simulator (each starts at the
# room's 23 C), into the one database: sessions 1, 2, 3 in the order run.
run() {
  local procedure="$work/points-${1//[^0-9-]/_}.toml"
  sed "s/\[POINTS\]/[$1]/" "$here/thermal_goal.toml" >"$procedure"
  bench_run "$db" "$procedure" -- --truth "$here/thermal_goal_truth.toml"
  seed=$((seed + 1))
}

# figure SESSION KEY [rig fit options...]: one figure of a dry-run fit, in nT.
figure() {
  local session="$1" key="$2"
  shift 2
  "$rig" --db "$db" --json fit "$session" --dry-run "$@" 2>/dev/null |
    python3 -c 'import json, sys
r = json.load(sys.stdin)["result"]
s, part = sys.argv[1].split(".")
print("%.3f" % r[s]["after"][part])' "$key"
}

run "-20, 20, 60"
run "40"
run "20"

printf '%-44s %s\n' "calibration, evaluated on" "after RMS / max|e| (nT)"
printf '%-44s %s / %s\n' "thermal linear (-20, 20, 60 C), 40 C session" \
  "$(figure 1 test_set.rms --thermal linear --test-session 2)" \
  "$(figure 1 test_set.max_abs --thermal linear --test-session 2)"
printf '%-44s %s / %s\n' "thermal scalar (total field only), 40 C" \
  "$(figure 1 test_set.rms --model scalar --thermal linear --test-session 2)" \
  "$(figure 1 test_set.max_abs --model scalar --thermal linear --test-session 2)"
printf '%-44s %s / %s\n' "oracle: fit at 40 C, in-sample" \
  "$(figure 2 fit_set.rms)" "$(figure 2 fit_set.max_abs)"
printf '%-44s %s / %s\n' "oracle: fit at 40 C, leave-one-out" \
  "$(figure 2 cross_validation.rms)" "$(figure 2 cross_validation.max_abs)"
printf '%-44s %s / %s\n' "20 C only, 40 C session" \
  "$(figure 3 test_set.rms --test-session 2)" "$(figure 3 test_set.max_abs --test-session 2)"
printf '%-44s %s / %s\n' "no temperature model (-20, 20, 60 C together)" \
  "$(figure 1 test_set.rms --test-session 2)" "$(figure 1 test_set.max_abs --test-session 2)"
printf '%-44s %s\n' "thermal, leave-one-temperature-out" \
  "$(figure 1 cross_validation.rms --thermal linear)"
