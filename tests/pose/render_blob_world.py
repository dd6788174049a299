#!/usr/bin/env python3
"""An independent test world for marker_pose: blobs of the marker rendered with OpenCV's
cv2.projectPoints (not mimic's camera model or renderer) along a smooth path with turns.

usage: render_blob_world.py RIG.yaml MARKER.yaml OUT_DIR [--frames N] [--seed S] [--noise-px P]
       [--half-angle-deg A]

Writes OUT_DIR/blobs.csv (frame,t,camera,u,v,colour) and OUT_DIR/truth.csv
(frame,t,x,y,z,qw,qx,qy,qz): x_world = q * x_marker + (x, y, z). An LED is drawn when the
camera lies inside its emission cone (angle between the radial LED axis and the line to the
camera below the half-angle) and the projection falls inside the image."""
import argparse
import math
import os

import cv2
import numpy as np
import yaml
from scipy.spatial.transform import Rotation


def read_rig(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    n = int(fs.getNode("camera_count").real())
    w = int(fs.getNode("image_width").real())
    h = int(fs.getNode("image_height").real())
    cams = []
    for c in range(n):
        K = fs.getNode("camera_%d_K" % c).mat()
        dist = fs.getNode("camera_%d_dist" % c).mat().reshape(-1)
        R = fs.getNode("camera_%d_R" % c).mat()
        t = fs.getNode("camera_%d_t" % c).mat().reshape(3)
        cams.append((K, dist, R, t))
    return cams, w, h


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rig")
    ap.add_argument("marker")
    ap.add_argument("out")
    ap.add_argument("--frames", type=int, default=400)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--noise-px", type=float, default=0.08)
    ap.add_argument("--half-angle-deg", type=float, default=None)
    a = ap.parse_args()
    cams, w, h = read_rig(a.rig)
    m = yaml.safe_load(open(a.marker))
    half = a.half_angle_deg if a.half_angle_deg is not None else m["emission_half_angle_deg"]
    colours = [c["name"] for c in m["colours"]]
    leds = [(np.array(l["position_mm"], float), colours.index(l["colour"])) for l in m["leds"]]
    rng = np.random.default_rng(a.seed)
    os.makedirs(a.out, exist_ok=True)
    fps = 50.0
    # A path unlike the synthetic rig's scenarios: a Lissajous sweep with a tumbling orientation.
    axis0 = rng.normal(size=3)
    axis0 /= np.linalg.norm(axis0)
    with open(os.path.join(a.out, "blobs.csv"), "w") as fb, \
            open(os.path.join(a.out, "truth.csv"), "w") as ft:
        fb.write("frame,t,camera,u,v,colour\n")
        ft.write("frame,t,x,y,z,qw,qx,qy,qz\n")
        for f in range(a.frames):
            t = f / fps
            pos = np.array([1200 + 300 * math.sin(0.7 * t), 250 * math.sin(1.1 * t + 0.3),
                            200 + 100 * math.sin(0.5 * t)])
            rot = Rotation.from_rotvec(axis0 * 0.9 * t) * \
                Rotation.from_euler("xyz", [0.6 * math.sin(0.8 * t), 0.5 * math.cos(0.6 * t), 0])
            R = rot.as_matrix()
            qx, qy, qz, qw = rot.as_quat()
            ft.write("%d,%.6f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f\n" %
                     (f, t, pos[0], pos[1], pos[2], qw, qx, qy, qz))
            for c, (K, dist, Rc, tc) in enumerate(cams):
                centre = -Rc.T @ tc
                for p, col in leds:
                    xw = R @ p + pos
                    n = R @ (p / np.linalg.norm(p))
                    v = centre - xw
                    cosang = n @ v / np.linalg.norm(v)
                    if cosang < math.cos(math.radians(half)):
                        continue
                    rvec, _ = cv2.Rodrigues(Rc)
                    uv, _ = cv2.projectPoints(xw.reshape(1, 1, 3), rvec, tc, K, dist)
                    u, vv = uv.reshape(2) + rng.normal(scale=a.noise_px, size=2)
                    if not (0 <= u <= w - 1 and 0 <= vv <= h - 1):
                        continue
                    fb.write("%d,%.6f,%d,%.4f,%.4f,%d\n" % (f, t, c, u, vv, col))


if __name__ == "__main__":
    main()
