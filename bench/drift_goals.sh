#!/usr/bin/env bash
# Issue 28's goals, side by side: sphere24 (paired, affine) on `rig sim` with a reference
# magnetometer (tests/data/reference-magnetometer.toml appended to the shipped profile), on a
# still day and on a drifting one (a 3 nT/sqrt(min) walk and a 20 nT, 60 s disturbance), each
# fitted with --drift reference and --drift none; and a still day without a reference at all.
# Prints the test set's after-RMS of each, for docs/benchmarks.md.
#
# With --revisit-every N, the revisits' goal instead (no reference magnetometer anywhere):
# sphere24 with `[drift] revisit_every = N` on a still day and on the drifting one, fitted with
# --drift revisits and --drift none, against sphere24 without revisits on a still day; and the
# time the revisits add by `rig validate`'s estimate.
#
#   bench/drift_goals.sh --rig BUILD/bin/rig [--seed 1] [--speed 20] [--work DIR]
#                        [--revisit-every N]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=bench/lib.sh
source "$here/lib.sh"
bench_options="--revisit-every"
bench_args drift_goals.sh 20 "$@"
revisit_every="${bench_extra[--revisit-every]:-}"
with_reference="$work/reference-rig.toml"
cat "$here/../drivers/profiles/default.toml" "$here/../tests/data/reference-magnetometer.toml" \
  >"$with_reference"
procedure="$here/../procedures/examples/sphere24.toml"

# run NAME PROFILE [rig sim options...]: one run of $procedure on its own simulator and database.
run() {
  local name="$1" profile="$2"
  shift 2
  local db="$work/$name.db"
  rm -f "$db" "$db-wal" "$db-shm"
  bench_run "$db" "$procedure" --rig "$profile" -- "$@"
}

# rms NAME [rig fit options...]: the test set's after-RMS of a dry-run fit of session 1.
rms() {
  local name="$1"
  shift
  "$rig" --db "$work/$name.db" --json fit 1 --dry-run "$@" 2>/dev/null |
    python3 -c 'import json, sys; print("%.3f" % json.load(sys.stdin)["result"]["test_set"]["after"]["rms"])'
}

if [[ -n "$revisit_every" ]]; then
  bare="$here/../drivers/profiles/default.toml"
  plain="$procedure"
  procedure="$work/sphere24-revisits.toml"
  { cat "$plain"; printf '\n[drift]\nrevisit_every = %s\n' "$revisit_every"; } >"$procedure"
  estimate() {
    "$rig" --rig "$bare" --json validate "$1" |
      python3 -c 'import json, sys; print("%.0f" % json.load(sys.stdin)["estimate"]["total_s"])'
  }
  run revisits-still "$bare"
  run revisits-drifting "$bare" --drift-walk 3 --disturbance 100:60:20,0,0
  procedure="$plain"
  run bare "$bare"
  printf '%-46s %s\n' "run, fit (revisit_every = $revisit_every)" "test after-RMS (nT)"
  printf '%-46s %s\n' "still, no revisits" "$(rms bare)"
  printf '%-46s %s\n' "still, revisits, --drift revisits" "$(rms revisits-still --drift revisits)"
  printf '%-46s %s\n' "still, revisits, --drift none" "$(rms revisits-still --drift none)"
  printf '%-46s %s\n' "drifting, --drift revisits" "$(rms revisits-drifting --drift revisits)"
  printf '%-46s %s\n' "drifting, --drift none" "$(rms revisits-drifting --drift none)"
  printf '%-46s %s\n' "estimated run time (s), without / with" \
    "$(estimate "$plain") / $(estimate "$work/sphere24-revisits.toml")"
  exit 0
fi

run still "$with_reference"
run drifting "$with_reference" --drift-walk 3 --disturbance 100:60:20,0,0
run bare "$here/../drivers/profiles/default.toml"

printf '%-46s %s\n' "run, fit" "test after-RMS (nT)"
printf '%-46s %s\n' "still, no reference logged" "$(rms bare)"
printf '%-46s %s\n' "still, reference logged, --drift reference" "$(rms still --drift reference)"
printf '%-46s %s\n' "still, reference logged, --drift none" "$(rms still --drift none)"
printf '%-46s %s\n' "drifting, --drift reference" "$(rms drifting --drift reference)"
printf '%-46s %s\n' "drifting, --drift none" "$(rms drifting --drift none)"
