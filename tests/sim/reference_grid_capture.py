#!/usr/bin/python3
"""Independent reference for a calibration grid capture (render-calibration-grid.yaml), with
OpenCV's Python bindings only: nothing of mimic is used.

Usage: reference_grid_capture.py DIR [THRESHOLD_DN]
DIR holds cam<i>/*.png, grid.csv, calibration-true.yaml and truth.csv (the rendered LED positions).

For every image of every camera (sorted glob, image k = frame k): the bright blobs (8-connected,
above the threshold), and the brightness-weighted centroid of the blob, compared with
cv2.projectPoints of the true LED position through the true (distorted) camera. For every frame
seen once by two cameras or more: the LED triangulated from the centroids (cv2.undistortPoints,
cv2.triangulatePoints on the first two cameras that see it) minus the node of grid.csv and minus
the true position. Prints `key value` lines.
"""
import glob
import os
import sys

import cv2
import numpy as np

BLACK_DN = 3.0


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    return header, rows


def read_rig(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    n = int(fs.getNode("camera_count").real())
    cams = []
    for i in range(n):
        K = fs.getNode("camera_%d_K" % i).mat()
        d = fs.getNode("camera_%d_dist" % i).mat().reshape(-1)
        R = fs.getNode("camera_%d_R" % i).mat()
        t = fs.getNode("camera_%d_t" % i).mat().reshape(3, 1)
        cams.append((K, d, R, t))
    return cams


def blobs(img, threshold):
    """Centroids and peaks of the 8-connected blobs above threshold (all channels summed)."""
    v = img.astype(np.float64)
    if v.ndim == 3:
        v = v.sum(axis=2) - 3 * BLACK_DN
    else:
        v = v - BLACK_DN
    v = np.clip(v, 0.0, None)
    mask = (v > threshold).astype(np.uint8)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    out = []
    for k in range(1, n):
        x, y, w, h, _ = stats[k]
        # The whole spot, not only its pixels above the threshold: the box grown by 4 px.
        x0, y0 = max(0, x - 4), max(0, y - 4)
        x1, y1 = min(v.shape[1], x + w + 4), min(v.shape[0], y + h + 4)
        win = v[y0:y1, x0:x1]
        ys, xs = np.mgrid[y0:y1, x0:x1]
        s = win.sum()
        out.append((float((win * xs).sum() / s), float((win * ys).sum() / s), float(win.max())))
    return out


def main():
    d = sys.argv[1]
    threshold = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    cams = read_rig(os.path.join(d, "calibration-true.yaml"))
    _, grid_rows = read_csv(os.path.join(d, "grid.csv"))
    grid = {int(r[0]): np.array([float(x) for x in r[1:4]]) for r in grid_rows}
    header, truth_rows = read_csv(os.path.join(d, "truth.csv"))
    col = {n: i for i, n in enumerate(header)}
    truth = {int(r[col["frame"]]): np.array([float(r[col[a]]) for a in "xyz"]) for r in truth_rows}
    frames = sorted(truth)
    print("frames", len(frames))
    print("cameras", len(cams))
    seen = {f: {} for f in frames}
    all_err = []
    for c, (K, dist, R, t) in enumerate(cams):
        files = sorted(glob.glob(os.path.join(d, "cam%d" % c, "*.png")))
        print("cam%d_images" % c, len(files))
        rvec = cv2.Rodrigues(R)[0]
        pts = np.array([truth[f] for f in frames])
        ref, _ = cv2.projectPoints(pts, rvec, t, K, dist)
        ref = ref.reshape(-1, 2)
        h = w = None
        counts = {0: 0, 1: 0, "many": 0}
        errs = []
        in_view = 0
        for k, f in enumerate(frames):
            img = cv2.imread(files[k], cv2.IMREAD_UNCHANGED)
            h, w = img.shape[:2]
            b = blobs(img, threshold)
            counts[len(b) if len(b) < 2 else "many"] += 1
            inside = (ref[k] > 5).all() and ref[k][0] < w - 5 and ref[k][1] < h - 5
            in_view += int(inside)
            if len(b) == 1:
                err = np.hypot(b[0][0] - ref[k][0], b[0][1] - ref[k][1])
                errs.append(err)
                seen[f][c] = (b[0][0], b[0][1])
        errs = np.array(errs)
        all_err += list(errs)
        print("cam%d_in_view" % c, in_view)
        print("cam%d_no_blob" % c, counts[0])
        print("cam%d_one_blob" % c, counts[1])
        print("cam%d_many_blobs" % c, counts["many"])
        if len(errs):
            print("cam%d_err_mean_px %.5f" % (c, errs.mean()))
            print("cam%d_err_max_px %.5f" % (c, errs.max()))
    if all_err:
        print("err_mean_px %.5f" % np.mean(all_err))
        print("err_rms_px %.5f" % np.sqrt(np.mean(np.square(all_err))))
        print("err_max_px %.5f" % np.max(all_err))
    # Triangulation from the centroids of the first two cameras that see a frame.
    dev_grid, dev_truth = [], []
    for f in frames:
        cs = sorted(seen[f])
        if len(cs) < 2:
            continue
        P, x = [], []
        for c in cs[:2]:
            K, dist, R, t = cams[c]
            u = cv2.undistortPoints(np.array([[seen[f][c]]]), K, dist).reshape(2, 1)
            P.append(np.hstack([R, t]))
            x.append(u)
        X = cv2.triangulatePoints(P[0], P[1], x[0], x[1]).reshape(4)
        X = X[:3] / X[3]
        dev_grid.append(X - grid[f])
        dev_truth.append(X - truth[f])
    if dev_grid:
        g, tr = np.array(dev_grid), np.array(dev_truth)
        print("triangulated", len(g))
        for a, name in enumerate("xyz"):
            print("grid_mean_%s_mm %.5f" % (name, g[:, a].mean()))
            print("grid_std_%s_mm %.5f" % (name, g[:, a].std(ddof=1)))
        print("truth_err_mean_mm %.5f" % np.linalg.norm(tr, axis=1).mean())
        print("truth_err_max_mm %.5f" % np.linalg.norm(tr, axis=1).max())
        t_minus_g = np.array([truth[f] - grid[f] for f in frames])
        for a, name in enumerate("xyz"):
            print("truth_minus_grid_std_%s_mm %.5f" % (name, t_minus_g[:, a].std(ddof=1)))


if __name__ == "__main__":
    main()
