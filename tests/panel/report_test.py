"""`mimic report` against an independent reading of the take's files (numpy): a take unlike the
demonstration (a helix with lost frames by several reasons, three cameras), for 60 s and 10 min.
usage: report_test.py MIMIC WORKDIR"""
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from check_util import check, finish, setup  # noqa: E402

mimic, work = setup(sys.argv)


REASONS = ["too few LEDs in view", "residual above limit", "no match"]


def make_take(d, seconds, seed):
    os.makedirs(d)
    rng = np.random.default_rng(seed)
    n = int(seconds * 30)  # 30 Hz, not the demonstrator's 25
    t = np.arange(n) / 30.0
    x = 1200 + 300 * np.cos(0.7 * t) + rng.normal(0, 0.4, n)
    y = -100 + 250 * np.sin(0.7 * t) + rng.normal(0, 0.4, n)
    z = 150 + 8 * t / seconds * 20 + rng.normal(0, 0.4, n)
    lost = rng.random(n) < 0.03
    why = rng.integers(0, len(REASONS), n)
    with open(os.path.join(d, "poses.csv"), "w") as f:
        f.write("frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px\n")
        for i in range(n):
            if lost[i]:
                f.write(f"{i},{t[i]:.6f},nan,nan,nan,nan,nan,nan,nan,lost: {REASONS[why[i]]},0,0.0000\n")
            else:
                f.write(f"{i},{t[i]:.6f},{x[i]:.4f},{y[i]:.4f},{z[i]:.4f},1,0,0,0,ok,9,{0.05 + 0.01 * (i % 7):.4f}\n")
    head = "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s,source\n"
    with open(os.path.join(d, "raw.csv"), "w") as f:
        f.write(head)
        for i in np.nonzero(~lost)[0]:
            f.write(f"{i},{t[i]:.6f},{x[i]:.4f},{y[i]:.4f},{z[i]:.4f},1,0,0,0,ok,,,0,tracked\n")
    k = np.ones(9) / 9
    fx, fy, fz = (np.convolve(v, k, mode="same") for v in (x, y, z))
    fx[:5], fy[:5], fz[:5] = x[:5], y[:5], z[:5]
    fx[-5:], fy[-5:], fz[-5:] = x[-5:], y[-5:], z[-5:]
    with open(os.path.join(d, "filtered.csv"), "w") as f:
        f.write(head)
        for i in range(n):
            f.write(f"{i},{t[i]:.6f},{fx[i]:.4f},{fy[i]:.4f},{fz[i]:.4f},1,0,0,0,ok,,,{100 + i % 50}.0000,smoothed\n")
    with open(os.path.join(d, "io.csv"), "w") as f:
        f.write("t,signal,value\n")
        for j, ts in enumerate(np.arange(5, seconds - 5, 10.0)):
            f.write(f"{ts:.3f},spray,{(j + 1) % 2}\n")
    with open(os.path.join(d, "run.log"), "w") as f:
        f.write("warning: stage 'pose' (marker_pose): marker_pose: 10 frames; camera 0 residual median 0.07 px, "
                "95th percentile 0.19 px; camera 1 residual median 0.05 px, 95th percentile 0.11 px; "
                "camera 2 residual median 0.31 px, 95th percentile 0.90 px\n")
    segs = []
    for j, b in enumerate(np.arange(0, seconds, 10.0)):
        segs.append(f"  - {{kind: motion, begin_s: {b}, end_s: {b + 10}, moves: {j + 3}, io_actions: 1, "
                    f"length_mm: {1000 + j}, demo_s: 10, programmed_s: {9.5 + 0.01 * j}}}")
    with open(os.path.join(d, "summary.yaml"), "w") as f:
        f.write("language: abb_rapid\nmain_file: MIMIC.mod\npositions: 77\nparts: 0\nfiles:\n"
                "  - {name: MIMIC.mod, lines: 120}\nnotes:\n  - a note\nmoves: 77\nsegments:\n" + "\n".join(segs) + "\n")
    return dict(t=t, x=x, y=y, z=z, lost=lost, why=why, fx=fx, fy=fy, fz=fz, segments=len(segs))


def svg(html, plot_id):
    m = re.search(r'<svg[^>]*id="' + plot_id + r'"[^>]*>(.*?)</svg>', html, re.S)
    tag = re.search(r'<svg[^>]*id="' + plot_id + r'"[^>]*>', html).group(0)
    attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', tag))
    paths = {}
    for p in re.findall(r"<path [^>]*/>", m.group(1)):
        a = dict(re.findall(r'([\w-]+)="([^"]*)"', p))
        paths[a["data-series"]] = a
    return attrs, paths


def pixel_xy(d):
    nums = [float(v) for v in re.findall(r"[ML]([-\d.]+) ([-\d.]+)", d) for v in v]
    return np.array(nums[0::2]), np.array(nums[1::2])


def check_take(name, seconds, seed, max_points=1200):
    d = os.path.join(work, name)
    ref = make_take(d, seconds, seed)
    out = os.path.join(work, name + ".html")
    t0 = time.perf_counter()
    r = subprocess.run([mimic, "report", d, "-o", out], capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    check(f"{name}: mimic report exits 0", r.returncode == 0, r.stderr)
    html = open(out).read()
    size = os.path.getsize(out)
    print(f"figure {name}: {seconds} s take, report {size} bytes, rendered in {elapsed:.3f} s")
    ok = ~ref["lost"]
    check(f"{name}: self-contained (no script, no external resource)",
          "<script" not in html and "http://" not in html.replace('xmlns="http://www.w3.org/2000/svg"', "") and "https://" not in html)
    # plan: raw and filtered series, counts and extents
    attrs, paths = svg(html, "plan")
    check(f"{name}: plan raw points = raw.csv rows", int(paths["raw"]["data-points"]) == ok.sum(), paths["raw"]["data-points"])
    check(f"{name}: plan filtered points = filtered.csv rows", int(paths["filtered"]["data-points"]) == len(ref["t"]))
    xs = np.concatenate([np.round(ref["x"][ok], 4), np.round(ref["fx"], 4)])
    ys = np.concatenate([np.round(ref["y"][ok], 4), np.round(ref["fy"], 4)])
    for key, want in (("data-x-min", xs.min()), ("data-x-max", xs.max()), ("data-y-min", ys.min()), ("data-y-max", ys.max())):
        check(f"{name}: plan {key}", abs(float(attrs[key]) - want) < 2e-3, (attrs[key], want))
    check(f"{name}: plan drawn <= {max_points}", all(int(p["data-drawn"]) <= max_points for p in paths.values()))
    # The drawn raw curve reaches exactly the data's extremes (decimation keeps them).
    vx0, vx1, vy0, vy1 = map(float, attrs["data-view"].split())
    bx, by, bw, bh = map(float, attrs["data-box"].split())
    px, py = pixel_xy(paths["raw"]["d"])
    rx, ry = np.round(ref["x"][ok], 4), np.round(ref["y"][ok], 4)
    want_px = (bx + (rx.min() - vx0) / (vx1 - vx0) * bw, bx + (rx.max() - vx0) / (vx1 - vx0) * bw)
    want_py = (by + (vy1 - ry.max()) / (vy1 - vy0) * bh, by + (vy1 - ry.min()) / (vy1 - vy0) * bh)
    check(f"{name}: plan raw pixel extent in x", abs(px.min() - want_px[0]) < 0.11 and abs(px.max() - want_px[1]) < 0.11, (px.min(), px.max(), want_px))
    check(f"{name}: plan raw pixel extent in y", abs(py.min() - want_py[0]) < 0.11 and abs(py.max() - want_py[1]) < 0.11, (py.min(), py.max(), want_py))
    # z(t): samples and filtered, time range
    attrs, paths = svg(html, "tz")
    check(f"{name}: z(t) samples = raw rows", int(paths["samples"]["data-points"]) == ok.sum())
    check(f"{name}: z(t) time range", abs(float(attrs["data-x-min"]) - ref["t"][0]) < 1e-3 and abs(float(attrs["data-x-max"]) - ref["t"][-1]) < 1e-3)
    zs = np.concatenate([np.round(ref["z"][ok], 4), np.round(ref["fz"], 4)])
    check(f"{name}: z(t) z range", abs(float(attrs["data-y-min"]) - zs.min()) < 2e-3 and abs(float(attrs["data-y-max"]) - zs.max()) < 2e-3)
    # speed: from the file's speed column, I/O lines
    attrs, paths = svg(html, "speedplot")
    check(f"{name}: speed range from filtered.csv", float(attrs["data-y-min"]) == 100 and float(attrs["data-y-max"]) == 149, (attrs["data-y-min"], attrs["data-y-max"]))
    n_io = len(np.arange(5, seconds - 5, 10.0))
    check(f"{name}: one line per I/O event", len(re.findall(r'<line class="io-o', html)) == n_io)
    # Table 5.4 and the reasons
    m = re.search(r'id="table54" data-frames="(\d+)" data-ok="(\d+)" data-lost="(\d+)"', html)
    check(f"{name}: table 5.4 counts", m and (int(m[1]), int(m[2]), int(m[3])) == (len(ref["t"]), ok.sum(), (~ok).sum()), m and m.groups())
    for j, reason in enumerate(REASONS):
        want = int(((~ok) & (ref["why"] == j)).sum())
        mm = re.search(r"<tr><td>" + re.escape(reason) + r"</td><td>(\d+)</td>", html)
        check(f"{name}: lost '{reason}'", mm and int(mm[1]) == want, (mm and mm[1], want))
    cams = re.findall(r"<tr><td>(\d)</td><td>([\d.]+)</td><td>([\d.]+)</td></tr>", html)
    check(f"{name}: residual per camera", cams == [("0", "0.07", "0.19"), ("1", "0.05", "0.11"), ("2", "0.31", "0.90")], cams)
    rows = re.findall(r"<tr><td>\d+</td><td>motion</td>", html)
    check(f"{name}: segment rows", len(rows) == min(200, ref["segments"]), len(rows))
    return size, elapsed


check_take("take60s", 60, 3)
size, _ = check_take("take10min", 600, 4)
check("10-minute report under 1.5 MB (decimated)", size < 1.5e6, size)

# Bad input: a clear message naming the file, a non-zero exit, no half-written output.
bad = os.path.join(work, "take60s")
with open(os.path.join(bad, "raw.csv"), "a") as f:
    f.write("77,1.0,12x,3,4,1,0,0,0,ok,,,0,tracked\n")
lines = sum(1 for _ in open(os.path.join(bad, "raw.csv")))
out = os.path.join(work, "bad.html")
r = subprocess.run([mimic, "report", bad, "-o", out], capture_output=True, text=True)
check("malformed raw.csv: exit 1 naming file:line", r.returncode == 1 and f"raw.csv:{lines}" in r.stderr, r.stderr)
check("malformed raw.csv: no output written", not os.path.exists(out) and not os.path.exists(out + ".part"))
r = subprocess.run([mimic, "report", os.path.join(work, "none"), "-o", out], capture_output=True, text=True)
check("missing take: exit 1 with the path", r.returncode == 1 and "none" in r.stderr, r.stderr)
r = subprocess.run([mimic, "report", work], capture_output=True, text=True)
check("no -o: exit 2", r.returncode == 2, r)
finish()
