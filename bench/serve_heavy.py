#!/usr/bin/env python3
"""Issue 25's figures: `rig serve` under heavy requests (reports of a large session).

    bench/serve_heavy.py --rig build/bin/rig --readings 1000000 [--path /api/sessions/1/report]
                         [--requests 20] [--parallel 4] [--work DIR] [--serve-arg ARG ...]

Makes (once per --work and --readings) a database of one imported session of --readings
readings (a golden-angle spiral of directions, an affine carrier, every fifth reading in the
test set) fitted with `rig fit`'s defaults, starts `rig serve --port 0` on it, and measures:

- `load`: --requests GETs of --path from --parallel clients at once, each on a new connection;
  a 503 is retried after its Retry-After (as a browser's reload would be): the server's
  resident memory (VmRSS of /proc/PID/status, sampled every 20 ms) at its peak during the
  load and 1 s after it, the wall time, and the 503s;
- `abandoned`: 3 clients send the request and close their connection after 1 s; the CPU the
  server uses (utime + stime of /proc/PID/stat) in the 2 s that follow, in cores;
- `sigterm`: 3 requests in flight for 1 s, then SIGTERM: the seconds until the process ends,
  and its exit status.

Prints one Markdown table row. Python's standard library only; Linux (/proc).
"""

import argparse
import http.client
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

HEADER = "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n"


def write_csv(path, n):
    with open(path, "w") as out:
        out.write(HEADER)
        for i in range(n):
            z = 1.0 - 2.0 * (i + 0.5) / n
            r = math.sqrt(1.0 - z * z)
            a = i * 2.399963229728653
            x, y, f = 48000 * r * math.cos(a), 48000 * r * math.sin(a), 48000 * z
            e = 5.0 * math.sin(i * 0.7)
            out.write(f"r{i},{'test' if i % 5 == 0 else 'fit'},{math.fmod(a * 57.3, 360.0):.4f},"
                      f"0,0,{x:.3f},{y:.3f},{f:.3f},{1.01 * x + 0.002 * y + 120 + e:.3f},"
                      f"{0.99 * y - 0.003 * f - 340 + e:.3f},{1.02 * f + 0.001 * x + 75 - e:.3f}\n")


def prepare(rig, work, n):
    db = os.path.join(work, f"heavy-{n}.db")
    if os.path.exists(db):
        return db
    csv = os.path.join(work, f"heavy-{n}.csv")
    write_csv(csv, n)
    subprocess.run([rig, "--db", db + ".tmp", "import", csv, "--sensor", "BENCH-1"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([rig, "--db", db + ".tmp", "fit", "1"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["sqlite3", db + ".tmp", "PRAGMA wal_checkpoint(TRUNCATE);"], check=True,
                   stdout=subprocess.DEVNULL)
    os.rename(db + ".tmp", db)
    os.remove(csv)
    return db


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime, stime


class Server:
    def __init__(self, rig, db, extra):
        self.proc = subprocess.Popen([rig, "--db", db, "serve", "--port", "0", *extra],
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline()
        if not line.startswith("listening http://127.0.0.1:"):
            sys.exit(f"serve_heavy.py: no ready line from rig serve: {line!r}")
        self.port = int(line.rsplit(":", 1)[1])

    def stop(self):
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()


def get(port, path):
    """The status of one GET on a new connection (retried after Retry-After while 503)."""
    refused = 0
    while True:
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=600)
        conn.request("GET", path, headers={"Host": f"127.0.0.1:{port}"})
        res = conn.getresponse()
        res.read()
        conn.close()
        if res.status != 503:
            return res.status, refused
        refused += 1
        time.sleep(float(res.getheader("Retry-After", "1")))


def load(server, path, requests, parallel):
    pid = server.proc.pid
    peak = [rss_mb(pid)]
    done = threading.Event()

    def sample():
        while not done.wait(0.02):
            peak[0] = max(peak[0], rss_mb(pid))

    results = []
    lock = threading.Lock()
    left = [requests]

    def client():
        while True:
            with lock:
                if left[0] == 0:
                    return
                left[0] -= 1
            r = get(server.port, path)
            with lock:
                results.append(r)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    start = time.monotonic()
    clients = [threading.Thread(target=client) for _ in range(parallel)]
    for t in clients:
        t.start()
    for t in clients:
        t.join()
    wall = time.monotonic() - start
    time.sleep(1.0)
    done.set()
    sampler.join()
    ok = sum(1 for status, _ in results if status == 200)
    return {"peak": peak[0], "after": rss_mb(pid), "wall": wall, "ok": ok,
            "refused": sum(r for _, r in results)}


def send_requests(port, path, n):
    socks = []
    for _ in range(n):
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
        socks.append(s)
    return socks


def abandoned(server, path):
    socks = send_requests(server.port, path, 3)
    time.sleep(1.0)
    for s in socks:
        s.close()
    time.sleep(0.2)
    before = cpu_seconds(server.proc.pid)
    time.sleep(2.0)
    return (cpu_seconds(server.proc.pid) - before) / 2.0


def sigterm(server, path):
    socks = send_requests(server.port, path, 3)
    time.sleep(1.0)
    start = time.monotonic()
    server.proc.send_signal(signal.SIGTERM)
    try:
        status = server.proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        status = "killed after 120 s"
    for s in socks:
        s.close()
    return time.monotonic() - start, status


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rig", required=True)
    parser.add_argument("--readings", type=int, default=1000000)
    parser.add_argument("--path", default="/api/sessions/1/report")
    parser.add_argument("--requests", type=int, default=20)
    parser.add_argument("--parallel", type=int, default=4)
    parser.add_argument("--work", default=None)
    parser.add_argument("--serve-arg", action="append", default=[],
                        help="an extra argument of rig serve (repeatable)")
    args = parser.parse_args()
    rig = os.path.abspath(args.rig)
    work = args.work or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    db = prepare(rig, work, args.readings)

    server = Server(rig, db, args.serve_arg)
    try:
        idle = rss_mb(server.proc.pid)
        r = load(server, args.path, args.requests, args.parallel)
        cores = abandoned(server, args.path)
    finally:
        server.stop()
    server = Server(rig, db, args.serve_arg)
    try:
        seconds, status = sigterm(server, args.path)
    finally:
        server.stop()
    print("| readings | path | answered | 503 retried | wall s | RSS idle MB | RSS peak MB "
          "| RSS after MB | cores after abandoning 3 | SIGTERM s (exit) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    print(f"| {args.readings} | {args.path} | {r['ok']}/{args.requests} | {r['refused']} "
          f"| {r['wall']:.1f} | {idle:.0f} | {r['peak']:.0f} | {r['after']:.0f} | {cores:.2f} "
          f"| {seconds:.2f} ({status}) |", flush=True)


if __name__ == "__main__":
    main()
