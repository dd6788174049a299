"""Figures of the panel (docs/panel.md), not a test: the online chain's frame rate with and
without 3 live views attached, and the report's size and render time for the demonstration.
usage: measure_panel.py MIMIC WORKDIR [RUNS]"""
import json
import os
import shutil
import subprocess
import sys
import threading
import time
import urllib.request

sys.path.insert(0, os.path.dirname(__file__))
from serve_util import Server  # noqa: E402

mimic, work = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def reader(base, stop, counts, i):
    with urllib.request.urlopen(base + "/api/live", timeout=120) as r:
        while not stop.is_set():
            line = r.readline()
            if not line:
                break
            if line.startswith(b"event: live"):
                counts[i] += 1


def one_run(srv, clients):
    stop = threading.Event()
    counts = [0] * clients
    threads = [threading.Thread(target=reader, args=(srv.base, stop, counts, i), daemon=True) for i in range(clients)]
    for t in threads:
        t.start()
    time.sleep(0.5)
    srv.request("POST", "/api/start", '{"realtime": false}')
    st = srv.wait_idle(600)
    stop.set()
    return st["frame_rate_hz"], st["elapsed_s"], [c / st["elapsed_s"] for c in counts]


srv = Server(mimic, os.path.join(work, "takes"))
try:
    rates = {0: [], 3: []}
    for _ in range(runs):
        for clients in (0, 3):
            hz, s, ev = one_run(srv, clients)
            rates[clients].append(hz)
            print(f"{clients} live views: {hz:.1f} frames/s over {s:.2f} s" + (f", {ev[0]:.1f} events/s per view" if ev else ""))
    a, b = sorted(rates[0])[len(rates[0]) // 2], sorted(rates[3])[len(rates[3]) // 2]
    print(f"figure: online chain (synthetic demo, unpaced) median {a:.1f} frames/s alone, {b:.1f} with 3 live views (ratio {b / a:.3f})")
    takes = json.loads(srv.request("GET", "/api/takes")[1])
    take = os.path.join(work, "takes", takes[0]["id"])
    t0 = time.perf_counter()
    subprocess.run([mimic, "report", take, "-o", os.path.join(work, "demo-report.html")], check=True)
    dt = time.perf_counter() - t0
    print(f"figure: report of the 60 s demonstration: {os.path.getsize(os.path.join(work, 'demo-report.html'))} bytes, {dt:.3f} s (mimic report, wall)")
finally:
    srv.close()
