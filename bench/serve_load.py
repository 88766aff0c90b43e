#!/usr/bin/env python3
"""Issue 24's figure: how long `rig serve` takes to answer a session page under load.

    bench/serve_load.py --rig build/bin/rig [--work DIR] [--seconds 20] [--clients 50]

Imports the paper's Table 1 (examples/paper-table1.csv) into a new database in --work, fits
it, starts `rig serve --port 0` on 127.0.0.1 and measures GET /sessions/1 (the session page
of a paper-sized session, with its report inline) in four scenarios, each bounded in count
and time (--seconds), printing a Markdown table of the latencies (p50, p99, max) and how many
requests failed or were refused (503):

- `alone`: one client, one request after another on a new connection each;
- `keep-alive`: --clients clients, each on one keep-alive connection, each its share of
  requests, all at once;
- `slowloris`: the one client while 8 connections send a request's header one byte every 2 s
  (each reconnects when the server drops it);
- `idle`: the one client while 100 connections are open and send nothing (reopened when
  dropped).

Everything runs on the loopback interface. The server listens on 127.0.0.1; the slow and idle
connections come from 127.0.0.2 and 127.0.0.3, and the keep-alive clients from 127.0.1.N (one
address each), as separate machines of a lab would: a server that caps connections per client
address must not be measured refusing the reviewers for the attacker's sake.
Python's standard library only.
"""

import argparse
import http.client
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PAGE = "/sessions/1"


def percentile(values, p):
    if not values:
        return float("nan")
    ordered = sorted(values)
    index = min(len(ordered) - 1, max(0, round(p / 100 * len(ordered) + 0.5) - 1))
    return ordered[index]


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.latencies = []
        self.failed = 0
        self.refused = 0

    def add(self, seconds, status):
        with self.lock:
            if status == 200:
                self.latencies.append(seconds)
            elif status == 503:
                self.refused += 1
            else:
                self.failed += 1


def get(conn, tally, port):
    start = time.monotonic()
    try:
        conn.request("GET", PAGE, headers={"Host": f"127.0.0.1:{port}"})
        res = conn.getresponse()
        res.read()
        tally.add(time.monotonic() - start, res.status)
        return res.status == 200 and not res.will_close
    except (OSError, http.client.HTTPException):
        tally.add(time.monotonic() - start, None)
        return False


def new_connection(port, source, timeout):
    return http.client.HTTPConnection("127.0.0.1", port, timeout=timeout,
                                      source_address=(source, 0))


def probe(port, tally, count, until, pause=0.05):
    """One client, a new connection per request, `count` requests or until `until`."""
    for _ in range(count):
        if time.monotonic() > until:
            break
        conn = new_connection(port, "127.0.0.1", max(1.0, until - time.monotonic()))
        get(conn, tally, port)
        conn.close()
        time.sleep(pause)


def keep_alive_client(port, source, tally, count, until):
    conn = new_connection(port, source, max(1.0, until - time.monotonic()))
    for _ in range(count):
        if time.monotonic() > until:
            break
        if not get(conn, tally, port):
            conn.close()
            conn = new_connection(port, source, max(1.0, until - time.monotonic()))
    conn.close()


def slow_connection(port, stop, interval=2.0):
    """Sends a request's header one byte every `interval` s, never ending it."""
    text = (f"GET {PAGE} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n" + "X-a: b\r\n" * 1000).encode()
    while not stop.is_set():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=5,
                                          source_address=("127.0.0.2", 0)) as s:
                for byte in text:
                    s.sendall(bytes([byte]))
                    if stop.wait(interval):
                        return
        except OSError:
            stop.wait(0.1)  # dropped by the server: connect again


def idle_connection(port, stop):
    """Connects and sends nothing; connects again when the server drops it."""
    while not stop.is_set():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=5,
                                          source_address=("127.0.0.3", 0)) as s:
                s.settimeout(0.5)
                while not stop.is_set():
                    try:
                        if not s.recv(4096):
                            break  # closed by the server (after a 503 or a timeout)
                    except socket.timeout:
                        continue
        except OSError:
            stop.wait(0.1)


def under_attack(port, seconds, target, n):
    stop = threading.Event()
    attackers = [threading.Thread(target=target, args=(port, stop), daemon=True)
                 for _ in range(n)]
    for t in attackers:
        t.start()
    time.sleep(1.0)  # let them connect
    tally = Tally()
    probe(port, tally, count=100000, until=time.monotonic() + seconds)
    stop.set()
    for t in attackers:
        t.join(timeout=10)
    return tally


def scenarios(port, args):
    results = []
    tally = Tally()
    probe(port, tally, count=200, until=time.monotonic() + args.seconds)
    results.append(("alone", tally))

    tally = Tally()
    until = time.monotonic() + args.seconds
    clients = [threading.Thread(target=keep_alive_client,
                                args=(port, f"127.0.1.{i + 1}", tally, args.requests, until))
               for i in range(args.clients)]
    for t in clients:
        t.start()
    for t in clients:
        t.join()
    results.append((f"keep-alive, {args.clients} clients", tally))

    results.append(("8 slowloris connections",
                    under_attack(port, args.seconds, slow_connection, 8)))
    results.append(("100 idle connections",
                    under_attack(port, args.seconds, idle_connection, 100)))
    return results


def prepare(rig, work, csv):
    db = os.path.join(work, "serve-load.db")
    for suffix in ("", "-wal", "-shm"):
        if os.path.exists(db + suffix):
            os.remove(db + suffix)
    subprocess.run([rig, "--db", db, "import", csv, "--sensor", "BENCH-1"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([rig, "--db", db, "fit", "1"], check=True, stdout=subprocess.DEVNULL)
    return db


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rig", required=True)
    parser.add_argument("--work", default=None)
    parser.add_argument("--csv", default=os.path.join(HERE, "..", "examples", "paper-table1.csv"),
                        help="the readings to import (default: the paper's Table 1)")
    parser.add_argument("--seconds", type=float, default=20.0,
                        help="bound on each scenario's time (default 20)")
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--requests", type=int, default=20,
                        help="requests per keep-alive client (default 20)")
    parser.add_argument("--serve-arg", action="append", default=[],
                        help="an extra argument of rig serve (repeatable)")
    args = parser.parse_args()
    work = args.work or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    db = prepare(os.path.abspath(args.rig), work, args.csv)
    server = subprocess.Popen([args.rig, "--db", db, "serve", "--port", "0", *args.serve_arg],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = server.stdout.readline()
        if not line.startswith("listening http://127.0.0.1:"):
            sys.exit(f"serve_load.py: no ready line from rig serve: {line!r}")
        port = int(line.rsplit(":", 1)[1])
        print("| scenario | answered | p50 ms | p99 ms | max ms | 503 | failed |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for name, t in scenarios(port, args):
            ms = [1000 * s for s in t.latencies]
            print(f"| {name} | {len(ms)} | {percentile(ms, 50):.0f} | {percentile(ms, 99):.0f} "
                  f"| {max(ms) if ms else float('nan'):.0f} | {t.refused} | {t.failed} |",
                  flush=True)
    finally:
        server.terminate()
        server.wait(timeout=30)


if __name__ == "__main__":
    main()
