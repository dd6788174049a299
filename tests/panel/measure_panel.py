"""Figures of the panel (docs/panel.md), not a test: the online chain's frame rate with and
without 3 live views attached, and the report's size and render time for the demonstration.
usage: measure_panel.py MIMIC WORKDIR [RUNS]"""
import json
import os
import subprocess
import sys
import threading
import time
import urllib.request

sys.path.insert(0, os.path.dirname(__file__))
from check_util import setup  # noqa: E402
from serve_util import Server  # noqa: E402

mimic, work = setup(sys.argv)
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3


def repeat_csv(src, dst, times, shift):
    """dst = src's rows `times` over, row k's cells through shift(cells, k)."""
    with open(src) as f:
        head, *rows = f.read().splitlines()
    with open(dst, "w") as f:
        f.write(head + "\n")
        for k in range(times):
            for r in rows:
                f.write(",".join(shift(r.split(","), k)) + "\n")


def reader(base, stop, counts, i):
    with urllib.request.urlopen(base + "/api/live", timeout=120) as r:
        while not stop.is_set():
            line = r.readline()
            if not line:
                break
            if line.startswith(b"event: live"):
                counts[i] += 1


def server_cpu_s(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def one_run(srv, clients):
    stop = threading.Event()
    counts = [0] * clients
    threads = [threading.Thread(target=reader, args=(srv.base, stop, counts, i), daemon=True) for i in range(clients)]
    for t in threads:
        t.start()
    time.sleep(0.5)
    cpu0 = server_cpu_s(srv.proc.pid)
    srv.request("POST", "/api/start", '{"realtime": false}')
    st = srv.wait_idle(600)
    cpu = server_cpu_s(srv.proc.pid) - cpu0
    stop.set()
    return st["frame_rate_hz"], st["elapsed_s"], [c / st["elapsed_s"] for c in counts], st["frames"] / st["cpu_s"], cpu


srv = Server(mimic, os.path.join(work, "takes"))
try:
    rates = {0: [], 3: []}
    per_cpu = {0: [], 3: []}
    server = {0: [], 3: []}
    for _ in range(runs):
        for clients in (0, 3):
            hz, s, ev, fpc, cpu = one_run(srv, clients)
            rates[clients].append(hz)
            per_cpu[clients].append(fpc)
            server[clients].append(cpu)
            print(f"{clients} live views: {hz:.1f} frames/s over {s:.2f} s, {fpc:.1f} frames per CPU second of the chain, "
                  f"server {cpu:.2f} CPU s" + (f", {ev[0]:.1f} events/s per view" if ev else ""))
    med = lambda v: sorted(v)[len(v) // 2]  # noqa: E731
    a, b = med(rates[0]), med(rates[3])
    print(f"figure: online chain (synthetic demo, unpaced) median {a:.1f} frames/s alone, {b:.1f} with 3 live views (ratio {b / a:.3f})")
    a, b = med(per_cpu[0]), med(per_cpu[3])
    print(f"figure: online chain per CPU second: median {a:.1f} frames alone, {b:.1f} with 3 live views (ratio {b / a:.3f})")
    print(f"figure: the server's CPU per 60 s demo: median {med(server[0]):.2f} s alone, {med(server[3]):.2f} s with 3 live views")
    takes = json.loads(srv.request("GET", "/api/takes")[1])
    take = os.path.join(work, "takes", takes[0]["id"])
    t0 = time.perf_counter()
    subprocess.run([mimic, "report", take, "-o", os.path.join(work, "demo-report.html")], check=True)
    dt = time.perf_counter() - t0
    print(f"figure: report of the 60 s demonstration: {os.path.getsize(os.path.join(work, 'demo-report.html'))} bytes, {dt:.3f} s (mimic report, wall)")
    # A 10-minute take through the real offline chain: the demonstration's poses and I/O repeated
    # ten times (program-from-trajectory.yaml, the robot clips the jump back to the start).
    long_dir = os.path.join(work, "long")
    os.makedirs(long_dir)
    repeat_csv(os.path.join(take, "poses.csv"), os.path.join(long_dir, "poses.csv"), 10,
               lambda c, k: [str(int(c[0]) + 1500 * k), f"{float(c[1]) + 60 * k:.6f}", *c[2:]])
    repeat_csv(os.path.join(take, "io.csv"), os.path.join(long_dir, "io.csv"), 10,
               lambda c, k: [f"{float(c[0]) + 60 * k:.6f}", *c[1:]])
    out = os.path.join(long_dir, "take")
    subprocess.run([mimic, "run", "program-from-trajectory.yaml", "--quiet", "--set", "source.path=" + os.path.join(long_dir, "poses.csv"),
                    "--set", "io.path=" + os.path.join(long_dir, "io.csv"), "--set", "out.dir=" + out, "--set", "robot.envelope=clip"],
                   check=True, capture_output=True)
    t0 = time.perf_counter()
    subprocess.run([mimic, "report", out, "-o", os.path.join(work, "long-report.html")], check=True)
    dt = time.perf_counter() - t0
    with open(os.path.join(out, "filtered.csv")) as f:
        n = sum(1 for _ in f) - 1
    print(f"figure: report of a 10-minute take ({n} filtered samples): {os.path.getsize(os.path.join(work, 'long-report.html'))} bytes, {dt:.3f} s")
finally:
    srv.close()
