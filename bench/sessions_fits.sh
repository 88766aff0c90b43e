#!/usr/bin/env bash
# Issue 23's figure: what `rig sessions` costs now that each session's row names its accepted
# fit and a newer candidate (one or two fit rows read per session, without their readings).
# Builds one database of N imports of the paper's Table 1, each fitted twice with its older
# fit accepted (the case that reads two rows), then times `rig sessions` and
# `rig sessions --json` with each --rig given (e.g. one built before the change and one after).
# Prints the median of --runs runs per binary.
#
#   bench/sessions_fits.sh --rig OLD/bin/rig --rig NEW/bin/rig [--sessions 200] [--runs 7]
#     [--work DIR]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rigs=() sessions=200 runs=7 work=""
while (($#)); do
  case "$1" in
    --rig) rigs+=("$(realpath "$2")"); shift 2 ;;
    --sessions) sessions="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) echo "sessions_fits.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
((${#rigs[@]})) || { echo "sessions_fits.sh: --rig PATH to a built rig (one or more)" >&2; exit 2; }
work="${work:-$(mktemp -d)}"
mkdir -p "$work"
db="$work/sessions.db"
csv="$here/../tests/data/paper-table1.csv"

# The database is made by the first rig given: the older one reads what it wrote.
rm -f "$db" "$db-wal" "$db-shm"
rig="${rigs[0]}"
for i in $(seq 1 "$sessions"); do
  "$rig" --db "$db" import "$csv" --sensor "S$i" >/dev/null
  "$rig" --db "$db" fit "$i" >/dev/null
  "$rig" --db "$db" fit "$i" --loss huber >/dev/null
  "$rig" --db "$db" accept "$i" --fit $((2 * i - 1)) --by bench >/dev/null 2>&1
done

median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
echo "| rig | sessions | rig sessions, s | rig sessions --json, s |"
echo "|---|---:|---:|---:|"
for rig in "${rigs[@]}"; do
  for json in "" "--json"; do
    for _ in $(seq 1 "$runs"); do
      start=$(date +%s.%N)
      "$rig" --db "$db" sessions $json >/dev/null
      echo "$(date +%s.%N) - $start" | bc
    done | median > "$work/median${json:+-json}"
  done
  echo "| $rig | $sessions | $(cat "$work/median") | $(cat "$work/median-json") |"
done
