#!/usr/bin/env bash
# Issue 29's goals, side by side on the simulator: the table time of a sphere24 run of one
# sensor against one run of N (default 8) sensors on one simulator (one unit id each), each
# sensor's fit against a run of that sensor alone on the same seeded truth, and one sensor
# silenced halfway through.
#
#   bench/batch_table_time.sh --rig build/bin/rig [--sensors 8] [--speed 20] [--work DIR]
#                             [--layout units|multiplexer]
#
# --layout multiplexer puts every slot on unit id 2 with contiguous register maps (a
# multiplexer board: one Modbus request a sample for all of them); the silenced-slot figure is
# then left out (silencing the one unit id silences every sensor).
#
# Table time: the first step's start to the last step's end of the run (its sessions' steps),
# homing not counted (the same for both). Prints one line per figure.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rig="" n=8 speed=20 work="" layout=units
while (($#)); do
  case "$1" in
    --rig) rig="$(realpath "$2")"; shift 2 ;;
    --sensors) n="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --layout) layout="$2"; shift 2 ;;
    *) echo "batch_table_time.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -n "$rig" ]] || { echo "batch_table_time.sh: --rig PATH to a built rig" >&2; exit 2; }
work="${work:-$(mktemp -d)}"
mkdir -p "$work"
profile="$work/batch.toml"

# The default profile with its [magnetometer] replaced by N slots (as tests/support/batch_profile.h).
python3 - "$here/../drivers/profiles/default.toml" "$n" "$layout" > "$profile" <<'PY'
import sys
text = open(sys.argv[1]).read()
n = int(sys.argv[2])
mux = sys.argv[3] == "multiplexer"
a, b = text.index("[magnetometer]\n"), text.index("[fixture.outputs]")
slots = ""
for i in range(1, n + 1):
    unit, base = (2, 200 + 8 * (i - 1)) if mux else (i + 1, 100)
    slots += f'''[[magnetometer]]
name = "slot{i}"
kind = "modbus"
unit_id = {unit}
noise_nT = 1.5
[magnetometer.registers]
sample_counter = {{ table = "input", address = {base}, type = "uint32" }}
x = {{ table = "input", address = {base + 2}, type = "int32", scale = 0.01 }}
y = {{ table = "input", address = {base + 4}, type = "int32", scale = 0.01 }}
z = {{ table = "input", address = {base + 6}, type = "int32", scale = 0.01 }}

'''
print(text[:a] + slots + text[b:], end="")
PY

sim_pid=""
stop_sim() { [[ -z "$sim_pid" ]] || { kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; sim_pid=""; }; }
trap stop_sim EXIT
# A fresh simulator (the same seed every time: the same truths), its port in $port.
start_sim() {
  stop_sim
  coproc SIM { exec "$rig" --rig "$profile" sim --port 0 --speed "$speed" --seed 29 "$@" 2>/dev/null; }
  sim_pid=$SIM_PID
  read -r line <&"${SIM[0]}"
  port="${line##*:}"
}
# Runs sphere24 with --sensors $1 into database $2; prints the table time in simulated seconds.
run_batch() {
  "$rig" --db "$2" --rig "$profile" --endpoint "127.0.0.1:$port" --json run sphere24 --yes \
    --time-scale "$speed" --sensors "$1" > "$2.json" 2> "$2.err" || true
  sqlite3 "$2" "SELECT (julianday(max(finished)) - julianday(min(started))) * 86400.0 * $speed
                FROM steps WHERE session_id = (SELECT min(session_id) FROM batch_sensors)"
}
all=""
for ((i = 1; i <= n; i++)); do all+="${all:+,}slot$i=SN-$i"; done

start_sim
one=$(run_batch "slot1=SN-1" "$work/one.db")
start_sim
many=$(run_batch "$all" "$work/many.db")
python3 -c "print(f'table time: 1 sensor {$one:.1f} s, $n sensors {$many:.1f} s, ratio {$many/$one:.3f}')"

# Each sensor alone (the same simulator truth: its slot), against its fit in the batch.
for ((i = 1; i <= n; i++)); do
  start_sim
  run_batch "slot$i=SN-$i" "$work/alone$i.db" > /dev/null
  python3 - "$work/many.db.json" "$work/alone$i.db" "$i" <<'PY'
import json, sqlite3, sys
batch = json.load(open(sys.argv[1]))
i = int(sys.argv[3])
sensor = batch["sensors"][i - 1]
def params(db, session, fit):
    row = sqlite3.connect(db).execute("SELECT result FROM fits WHERE id = ? AND session_id = ?",
                                      (fit, session)).fetchone()
    return json.loads(row[0])["parameters"]
a = params(sys.argv[1].replace(".json", ""), sensor["session"], sensor["fit"]["id"])
alone_db = sqlite3.connect(sys.argv[2])
fit_id, session = alone_db.execute("SELECT id, session_id FROM fits ORDER BY id DESC").fetchone()
b = params(sys.argv[2], session, fit_id)
worst = max(abs(p["value"] - q["value"]) / (p["std_error"] ** 2 + q["std_error"] ** 2) ** 0.5
            for p, q in zip(a, b))
print(f"slot{i}: batch vs alone, largest parameter difference {worst:.2f} combined standard errors"
      f" (after RMS {sensor['fit']['after_rms_nT']:.2f} nT in the batch)")
PY
done

# One sensor silenced halfway (the run takes about $many simulated seconds after homing).
[[ "$layout" == units ]] || exit 0
half=$(python3 -c "print(round($many / 2 + 30))")
victim=slot$((n < 3 ? n : 3))
start_sim --fault "silence@${half}s/$victim"
run_batch "$all" "$work/fault.db" > /dev/null
jq -r '.sensors[] | "\(.slot): \(.status)\(if .fit then ", fitted, after RMS \(.fit.after_rms_nT * 100 | round / 100) nT" else "" end)"' \
  "$work/fault.db.json"
