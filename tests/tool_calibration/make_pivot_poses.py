"""Independent ground truth for the tool-calibration tests: a synthetic pivot recording.

A tool whose tip sits at TIP (marker frame, mm) is held in a divot at PIVOT (base frame, mm) and
tilted about it; the tracker reports the marker pose with position noise (sigma per axis) and a
matching orientation noise (sigma / marker radius, rad, about a random axis). Written as the
tracker's pose CSV (frame,t,x,y,z,qw,qx,qy,qz,status). Rotations from scipy.spatial.transform.

usage: make_pivot_poses.py OUT.csv TRUTH.txt [--mode M] [--poses N] [--seed S] [--noise-mm X]
       [--tilt-deg A] [--no-spin] [--tip X,Y,Z] [--pivot X,Y,Z]
modes: pivot (tilt in every direction up to A deg, free spin about the tool axis),
       outliers (pivot, 8 % of the poses displaced by 5-20 mm: the tip slipped),
       one_axis (tilt about a single axis only: degenerate), small (tilt up to 1 deg, no spin:
       degenerate),
       lost (every row lost), nonfinite (one ok row with x = nan)
TRUTH.txt: "tip x y z" and "pivot x y z" lines.
Run with /usr/bin/python3.
"""
import argparse

import numpy as np
from scipy.spatial.transform import Rotation as Rot

MARKER_RADIUS_MM = 50.0  # the demonstrator marker (pipelines/markers/dodecahedron20.yaml)


def vec(text):
    return np.array([float(v) for v in text.split(",")])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("truth")
    ap.add_argument("--mode", default="pivot")
    ap.add_argument("--poses", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--noise-mm", type=float, default=0.1)
    ap.add_argument("--tilt-deg", type=float, default=30.0)
    ap.add_argument("--no-spin", action="store_true", help="no turning about the tool axis")
    ap.add_argument("--tip", type=vec, default=vec("8.5,-12.0,-165.0"))
    ap.add_argument("--pivot", type=vec, default=vec("1150.0,80.0,120.0"))
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    n = a.poses
    # Upright: the marker above the tip (the tip at -z in the marker frame), turned a little so
    # that no axis of the marker lines up with the base frame.
    upright = Rot.from_euler("zyx", [37.0, 4.0, -3.0], degrees=True)
    tilt_max = np.radians(1.0 if a.mode == "small" else a.tilt_deg)
    rows = []
    for i in range(n):
        if a.mode == "one_axis":
            axis = np.array([0.0, 1.0, 0.0])
            angle = rng.uniform(-tilt_max, tilt_max)
            spin = 0.0
        else:
            phi = rng.uniform(0, 2 * np.pi)
            axis = np.array([np.cos(phi), np.sin(phi), 0.0])
            # uniform over the spherical cap of half-angle tilt_max
            angle = np.arccos(1 - rng.uniform() * (1 - np.cos(tilt_max)))
            spin = 0.0 if a.mode == "small" or a.no_spin else rng.uniform(-np.pi, np.pi)
        r = Rot.from_rotvec(axis * angle) * upright * Rot.from_rotvec([0.0, 0.0, spin])
        t = a.pivot - r.apply(a.tip)
        if a.mode == "outliers" and rng.uniform() < 0.08:
            d = rng.normal(size=3)
            t = t + d / np.linalg.norm(d) * rng.uniform(5.0, 20.0)
        # tracking noise: position per axis, orientation about a random axis
        t = t + rng.normal(scale=a.noise_mm, size=3)
        r = Rot.from_rotvec(rng.normal(scale=a.noise_mm / MARKER_RADIUS_MM, size=3)) * r
        x, y, z, w = r.as_quat()
        status = "lost" if a.mode == "lost" else "ok"
        rows.append([i, i / 30.0, t[0], t[1], t[2], w, x, y, z, status])
    # a few lost rows, as a real recording has them
    for i in range(0, n, 37):
        rows[i][9] = "lost"
    with open(a.out, "w") as f:
        f.write("frame,t,x,y,z,qw,qx,qy,qz,status\n")
        for k, row in enumerate(rows):
            x = "nan" if a.mode == "nonfinite" and k == n // 2 else f"{row[2]:.4f}"
            if row[9] == "lost" and a.mode != "nonfinite":
                f.write(f"{row[0]},{row[1]:.6f},,,,,,,,lost\n")
            else:
                f.write(f"{row[0]},{row[1]:.6f},{x},{row[3]:.4f},{row[4]:.4f},"
                        f"{row[5]:.8f},{row[6]:.8f},{row[7]:.8f},{row[8]:.8f},{row[9]}\n")
    with open(a.truth, "w") as f:
        f.write("tip %.6f %.6f %.6f\n" % tuple(a.tip))
        f.write("pivot %.6f %.6f %.6f\n" % tuple(a.pivot))


if __name__ == "__main__":
    main()
