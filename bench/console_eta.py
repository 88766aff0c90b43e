#!/usr/bin/env python3
"""The operator's console against `rig sim` (issue 26): the ETA `rig run` prints at each step
against the time the run really had left, how long a Ctrl-C waits for its first answer, and
how long homing takes after a run of the paper's procedure.

  bench/console_eta.py RIG [--speed S] [--procedures DIR]

RIG is the binary to measure (e.g. /tmp/rig-before/rig, build/bin/rig). Runs, each on a fresh
database and the same simulator:
  1. quick6, then paper (fresh table): the printed ETA of every stored step vs. the time left;
  2. paper again: homing after the first paper run (the "homed" event minus "prepared"); a
     SIGINT during the move after step 10 (time to the first line that answers it: any
     line printed after the signal); then `rig resume` to the end, ETA vs. time left again.
The ETA error of step k is (ETA - left) / left, from the second step on. stderr is a pipe:
one line per stored step, as in logs.
"""
import argparse
import os
import re
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from datetime import datetime

ETA = re.compile(r"(\d+)/(\d+).*ETA (?:(\d+)h(\d+)m|(\d+)m(\d+)s)\s*$")


def eta_seconds(m):
    if m.group(3):
        return int(m.group(3)) * 3600 + int(m.group(4)) * 60
    return int(m.group(5)) * 60 + int(m.group(6))


def run(rig, argv, env, interrupt_after=None):
    """Runs rig; returns [(t, line)], the SIGINT time (or None), the end time."""
    start = time.monotonic()
    child = subprocess.Popen([rig] + argv, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                             text=True, env=env, bufsize=1)
    lines, sent = [], None
    for line in child.stderr:
        now = time.monotonic() - start
        lines.append((now, line.rstrip("\n")))
        m = ETA.search(line)
        if interrupt_after and sent is None and m and int(m.group(1)) == interrupt_after:
            time.sleep(0.3)  # into the next step's move
            child.send_signal(signal.SIGINT)
            sent = time.monotonic() - start
    child.wait()
    return lines, sent, time.monotonic() - start


def eta_table(name, lines, end):
    print(f"{name}: step  ETA printed  time left  error")
    errors = []
    for t, line in lines:
        m = ETA.search(line)
        if not m:
            continue
        step, eta, left = int(m.group(1)), eta_seconds(m), end - t
        err = (eta - left) / left if left > 0.5 else float("nan")
        if step >= 2 and left > 0.5:
            errors.append(abs(err))
        print(f"  {step:3d}  {eta:8d} s  {left:7.1f} s  {err:+6.0%}")
    if errors:
        print(f"  worst |error| from step 2 on: {max(errors):.0%}")


def homing_seconds(db):
    con = sqlite3.connect(db)
    times = {}
    for kind, t in con.execute("SELECT kind, time FROM events ORDER BY id"):
        times.setdefault(kind, []).append(datetime.fromisoformat(t.replace("Z", "+00:00")))
    con.close()
    return [(h - p).total_seconds() for p, h in zip(times.get("prepared", []), times.get("homed", []))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rig")
    ap.add_argument("--speed", default="1")
    ap.add_argument("--procedures",
                    default=os.path.join(os.path.dirname(__file__), "..", "procedures", "examples"))
    a = ap.parse_args()
    sim = subprocess.Popen([a.rig, "sim", "--port", "0", "--speed", a.speed],
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    endpoint = sim.stdout.readline().split()[1]
    env = dict(os.environ)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            common = ["--endpoint", endpoint, "--yes", "--time-scale", a.speed]
            for name in ("quick6", "paper"):
                db = os.path.join(tmp, name + ".db")
                lines, _, end = run(a.rig, ["run", os.path.join(a.procedures, name + ".toml"),
                                            "--db", db] + common, env)
                eta_table(name, lines, end)
                print(f"  homing {homing_seconds(db)} s")
            db = os.path.join(tmp, "again.db")
            lines, sent, _ = run(a.rig, ["run", os.path.join(a.procedures, "paper.toml"),
                                         "--db", db] + common, env, interrupt_after=10)
            print(f"paper again: homing after a paper run {homing_seconds(db)} s")
            if sent is not None:
                after = [(t, l) for t, l in lines if t >= sent]
                if after:
                    print(f"  SIGINT -> first answer {after[0][0] - sent:.3f} s: {after[0][1]!r}")
            lines, _, end = run(a.rig, ["resume", "1", "--db", db] + common, env)
            eta_table("paper resumed", lines, end)
            print(f"  homing at the resume {homing_seconds(db)[-1:]} s")
    finally:
        sim.terminate()
        sim.wait()


if __name__ == "__main__":
    sys.exit(main())
