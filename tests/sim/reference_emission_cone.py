#!/usr/bin/python3
"""Independent reference for the synthetic rig's emission cone, with numpy, yaml and OpenCV only.

Usage: reference_emission_cone.py DIR MARKER.yaml
DIR holds cam<i>/*.png (noise-free colour frames rendered without motion blur), calibration.yaml
and truth.csv (the true marker poses, frame k = image k).

For every LED of every frame and camera, the angle between the LED's normal (the radial direction
of its position in the marker file, rotated by the true pose) and the ray to the camera centre,
and its pixel by cv2.projectPoints. An LED more than MARGIN_DEG inside the file's
emission_half_angle_deg must be lit at its pixel; one more than MARGIN_DEG outside must be dark
there (checked where no other LED that may be lit projects nearby). For cones up to 90 deg the
marker body cannot hide an LED inside its cone, so the angle alone decides. Prints `key value`
lines: the number of LEDs predicted visible per view, those found lit, and the mismatches.
"""
import glob
import os
import sys

import cv2
import numpy as np
import yaml

MARGIN_DEG = 0.6  # the renderer's rim dims the LED over the degree around the cone edge
BLACK_DN = 3.0
LIT_DN = 4.0  # summed over the three channels, above the black level
BORDER_PX = 6.0


def read_rig(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    cams = []
    for i in range(int(fs.getNode("camera_count").real())):
        K = fs.getNode("camera_%d_K" % i).mat()
        d = fs.getNode("camera_%d_dist" % i).mat().reshape(-1)
        R = fs.getNode("camera_%d_R" % i).mat()
        t = fs.getNode("camera_%d_t" % i).mat().reshape(3, 1)
        cams.append((K, d, R, t))
    return cams, int(fs.getNode("image_width").real()), int(fs.getNode("image_height").real())


def quat_to_matrix(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def main():
    d, marker_file = sys.argv[1], sys.argv[2]
    with open(marker_file) as f:
        marker = yaml.safe_load(f)
    half = float(marker["emission_half_angle_deg"])
    assert half <= 90.0, "this reference ignores the marker body: cones up to 90 deg only"
    leds = np.array([led["position_mm"] for led in marker["leds"]], dtype=float)
    normals = leds / np.linalg.norm(leds, axis=1, keepdims=True)
    cams, W, H = read_rig(os.path.join(d, "calibration.yaml"))
    with open(os.path.join(d, "truth.csv")) as f:
        header = f.readline().strip().split(",")
        col = {n: i for i, n in enumerate(header)}
        rows = [line.strip().split(",") for line in f if line.strip()]
    views = 0
    predicted = lit_found = missed = dark_checked = dark_lit = 0
    per_view = []
    for c, (K, dist, R, t) in enumerate(cams):
        files = sorted(glob.glob(os.path.join(d, "cam%d" % c, "*.png")))
        assert len(files) == len(rows), (len(files), len(rows))
        centre = (-R.T @ t).reshape(3)
        rvec = cv2.Rodrigues(R)[0]
        for k, r in enumerate(rows):
            p = np.array([float(r[col[a]]) for a in "xyz"])
            Rm = quat_to_matrix(*[float(r[col[a]]) for a in ("qw", "qx", "qy", "qz")])
            world = leds @ Rm.T + p
            n_world = normals @ Rm.T
            to_cam = centre - world
            cosang = (n_world * to_cam).sum(axis=1) / np.linalg.norm(to_cam, axis=1)
            angle = np.degrees(np.arccos(np.clip(cosang, -1.0, 1.0)))
            px, _ = cv2.projectPoints(world, rvec, t, K, dist)
            px = px.reshape(-1, 2)
            inside = ((px[:, 0] > BORDER_PX) & (px[:, 1] > BORDER_PX) &
                      (px[:, 0] < W - 1 - BORDER_PX) & (px[:, 1] < H - 1 - BORDER_PX))
            img = cv2.imread(files[k], cv2.IMREAD_UNCHANGED).astype(float)
            v = np.clip(img.sum(axis=2) - 3 * BLACK_DN, 0.0, None)

            def light_at(q):
                x, y = int(round(q[0])), int(round(q[1]))
                return v[y - 1:y + 2, x - 1:x + 2].max()

            on = inside & (angle < half - MARGIN_DEG)
            maybe = angle < half + MARGIN_DEG
            views += 1
            per_view.append(int(on.sum()))
            for i in np.nonzero(on)[0]:
                predicted += 1
                if light_at(px[i]) > LIT_DN:
                    lit_found += 1
                else:
                    missed += 1
            for i in np.nonzero(inside & ~maybe)[0]:
                others = [j for j in np.nonzero(maybe)[0]]
                if others and np.min(np.linalg.norm(px[others] - px[i], axis=1)) < 10.0:
                    continue
                dark_checked += 1
                dark_lit += int(light_at(px[i]) > LIT_DN)
    per_view = np.array(per_view)
    print("half_angle_deg %g" % half)
    print("views", views)
    print("visible_per_view_mean %.4f" % per_view.mean())
    print("visible_per_view_min %d" % per_view.min())
    print("predicted_visible", predicted)
    print("found_lit", lit_found)
    print("missed", missed)
    print("dark_checked", dark_checked)
    print("dark_but_lit", dark_lit)


if __name__ == "__main__":
    main()
