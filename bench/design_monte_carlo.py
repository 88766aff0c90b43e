#!/usr/bin/env python3
"""Is the prediction true? (issue 27, goal 3)

Runs each procedure N times through the run engine against `rig sim` (Modbus TCP on
127.0.0.1, a fresh simulator and database per run, seeds 1..N), fits it as `rig run` does, and
compares the scatter of each fitted parameter over the runs (the empirical standard error) with
the standard error `rig validate` predicts for the procedure. Runs go through the engine, not a
solver-level replica, so that everything the simulator does (its truth's A != I, offsets and
carrier, the encoders' angle noise, the samples' timing, the paired phases) is in them.

  bench/design_monte_carlo.py --rig build/bin/rig --runs 50 --speed 100

Writes a markdown table to stdout; per-run figures to --out (CSV).
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# (label, procedure file or None, `rig design` arguments when designed)
PROCEDURES = [
    ("sphere24 (affine)", os.path.join(ROOT, "procedures/examples/sphere24.toml"), None),
    ("designed affine", None, ["--model", "affine", "--target", "b=0.532nT,A=15.994ppm"]),
    ("sphere60 (scalar)", os.path.join(HERE, "design/sphere60-scalar.toml"), None),
    ("designed scalar", None, ["--model", "scalar", "--target", "b=2.655nT,M=60.60ppm"]),
    ("designed attitude", None, ["--model", "attitude", "--target", "b=0.377nT,A=11.31ppm"]),
]


def rig(binary, *args, db=None, endpoint=None):
    cmd = [binary]
    if db:
        cmd += ["--db", db]
    if endpoint:
        cmd += ["--endpoint", endpoint]
    cmd += ["--json", *args]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout) if out.stdout.strip() else None


def in_lab_units(name, value):
    return value if name.startswith("b") else value * 1e6  # b in nT, A and M entries in ppm


def one_run(binary, procedure, seed, speed, work):
    db = os.path.join(work, f"run-{seed}.db")
    sim = subprocess.Popen([binary, "sim", "--port", "0", "--seed", str(seed), "--speed",
                            str(speed)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                           text=True)
    try:
        ready = sim.stdout.readline().split()  # "listening HOST:PORT": the readiness signal
        if len(ready) != 2 or ready[0] != "listening":
            raise RuntimeError(f"rig sim did not start: {ready}")
        rig(binary, "run", procedure, "--yes", "--time-scale", str(speed), db=db,
            endpoint=ready[1])
        report = rig(binary, "report", "1", db=db)
    finally:
        sim.terminate()
        sim.wait()
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(db + suffix):
                os.remove(db + suffix)
    out = {p["name"]: (in_lab_units(p["name"], p["value"]),
                       in_lab_units(p["name"], p["std_error"]))
           for p in report["result"]["parameters"]}
    outliers = len(report["result"]["outliers"] or [])
    if outliers:
        print(f"seed {seed}: {outliers} outlier(s) flagged", file=sys.stderr)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rig", default=os.path.join(ROOT, "build/bin/rig"))
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--first-seed", type=int, default=1,
                        help="seeds FIRST..FIRST+RUNS-1 (another 50 draws: --first-seed 51)")
    parser.add_argument("--speed", type=float, default=100.0)
    parser.add_argument("--only", action="append", help="labels to run (default: all)")
    parser.add_argument("--out", default="design_monte_carlo.csv")
    parser.add_argument("--resume", help="a CSV an earlier run wrote: its runs are not repeated")
    args = parser.parse_args()

    # --resume: the runs of an earlier --out (same seeds), fitted again only where missing.
    done = {}
    if args.resume:
        with open(args.resume, newline="") as earlier:
            for row in csv.DictReader(earlier):
                seed_runs = done.setdefault(row["procedure"], {})
                seed_runs.setdefault(int(row["seed"]), {})[row["parameter"]] = (
                    float(row["value"]), float(row["fit_std_error"]))

    rows = []
    with tempfile.TemporaryDirectory() as work, open(args.out, "w", newline="") as out:
        per_run = csv.writer(out)
        per_run.writerow(["procedure", "seed", "parameter", "value", "fit_std_error"])
        for label, procedure, design in PROCEDURES:
            if args.only and label not in args.only:
                continue
            if design:
                procedure = os.path.join(work, label.replace(" ", "-") + ".toml")
                rig(args.rig, "design", *design, "-o", procedure)
            predicted = {e["name"]: e["std_error"]
                         for e in rig(args.rig, "validate", procedure)["prediction"]
                         ["standard_errors"]}
            runs = []
            for seed in range(args.first_seed, args.first_seed + args.runs):
                if seed in done.get(label, {}):
                    runs.append(done[label][seed])
                else:
                    runs.append(one_run(args.rig, procedure, seed, args.speed, work))
                for name, (value, se) in runs[-1].items():
                    per_run.writerow([label, seed, name, repr(value), repr(se)])
                print(f"{label}: run {seed - args.first_seed + 1}/{args.runs}", file=sys.stderr)
            ratios, fit_ratios = {}, {}
            for name, p in predicted.items():
                if name not in runs[0]:
                    continue  # the attitude model's installation angles: not fit parameters
                values = [r[name][0] for r in runs]
                ratios[name] = statistics.stdev(values) / p
                fit_ratios[name] = statistics.mean(r[name][1] for r in runs) / p
            rows.append((label, ratios, fit_ratios))

    print(f"{args.runs} runs each, `rig sim --speed {args.speed:g}`, seeds "
          f"{args.first_seed}..{args.first_seed + args.runs - 1}\n")
    print("| procedure | empirical / predicted: min | median | max | worst parameter | "
          "within 20 % | fit's own s.e. / predicted: median |")
    print("|---|---:|---:|---:|---|---:|---:|")
    for label, ratios, fit_ratios in rows:
        values = sorted(ratios.values())
        worst = max(ratios, key=lambda n: abs(ratios[n] - 1))
        within = sum(1 for v in values if abs(v - 1) <= 0.2)
        print(f"| {label} | {values[0]:.2f} | {statistics.median(values):.2f} | "
              f"{values[-1]:.2f} | {worst} {ratios[worst]:.2f} | {within}/{len(values)} | "
              f"{statistics.median(fit_ratios.values()):.2f} |")
    # The sampling error of a standard deviation from n runs: about 1 / sqrt(2 (n - 1)).
    print(f"\n(one standard deviation of an empirical s.e. from {args.runs} runs: "
          f"{100 / math.sqrt(2 * (args.runs - 1)):.0f} %)")


if __name__ == "__main__":
    main()
