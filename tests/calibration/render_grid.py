#!/usr/bin/env python3
"""Independent renderer of a grid calibration capture (thesis §4.2, §5.2.1) for the tests.

Cameras unlike the demonstrator rig (other image size, focal lengths, strong distortion, 2 or 3
cameras) look at a box of grid nodes; for every node each camera gets one image with a Gaussian
LED spot at cv2.projectPoints of the node (the pixel-integrated PSF, exact through erf), a
background, Gaussian noise and a hot pixel. Written: cam<i>/%04d.png (colour, or single-channel
RGGB Bayer mosaics), grid.csv (frame,x,y,z as the robot reports it: the true position plus robot
noise) and true.yaml (cv2.FileStorage, the rig calibration format), truth.csv (frame and the true
pixel of each camera, nan when outside the image).
"""
import argparse
import math
import os

import cv2
import numpy as np
from scipy.special import erf


def look_at(centre, target, up=(0.0, 0.0, 1.0)):
    z = np.asarray(target, float) - np.asarray(centre, float)
    z /= np.linalg.norm(z)
    x = np.cross(-np.asarray(up, float), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.vstack([x, y, z])
    t = -R @ np.asarray(centre, float)
    return R, t


CAMERAS = [
    # centre (mm), fx, fy, cx, cy, dist k1 k2 p1 p2 k3
    dict(centre=(300.0, -1120.0, 800.0), f=(790.0, 786.0), c=(489.0, 352.0),
         dist=(-0.28, 0.11, 0.0012, -0.0009, -0.018)),
    dict(centre=(-960.0, -750.0, 680.0), f=(860.0, 857.0), c=(474.0, 369.0),
         dist=(-0.21, 0.07, -0.0007, 0.0011, 0.0)),
    dict(centre=(1080.0, 830.0, 830.0), f=(720.0, 722.0), c=(486.0, 358.0),
         dist=(-0.33, 0.16, 0.0005, 0.0004, -0.04)),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--cameras", type=int, default=2)
    ap.add_argument("--bayer", action="store_true", help="single-channel RGGB mosaics")
    ap.add_argument("--width", type=int, default=960)
    ap.add_argument("--height", type=int, default=720)
    ap.add_argument("--box-min", type=float, nargs=3, default=(-500.0, -500.0, 0.0))
    ap.add_argument("--box-max", type=float, nargs=3, default=(500.0, 500.0, 400.0))
    ap.add_argument("--spacing", type=float, default=100.0)
    ap.add_argument("--robot-noise-mm", type=float, default=0.1)
    ap.add_argument("--noise-dn", type=float, default=2.0)
    ap.add_argument("--sigma-px", type=float, default=1.4)
    ap.add_argument("--peak-dn", type=float, default=180.0)
    ap.add_argument("--reflection-every", type=int, default=0,
                    help="every n-th image of camera 0 gets a second spot as bright as the LED")
    ap.add_argument("--blind-camera", type=int, default=-1, help="this camera looks away")
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    W, H = a.width, a.height

    axes = [np.arange(lo, hi + 1e-9, a.spacing) for lo, hi in zip(a.box_min, a.box_max)]
    nodes = np.array([(x, y, z) for z in axes[2] for y in axes[1] for x in axes[0]], float)
    actual = nodes + rng.normal(0.0, a.robot_noise_mm, nodes.shape) if a.robot_noise_mm > 0 else nodes
    target = 0.5 * (np.asarray(a.box_min) + np.asarray(a.box_max))

    cams = []
    for i in range(a.cameras):
        spec = CAMERAS[i]
        aim = target if i != a.blind_camera else np.asarray(spec["centre"]) * 2.0 - target
        R, t = look_at(spec["centre"], aim)
        K = np.array([[spec["f"][0], 0, spec["c"][0]], [0, spec["f"][1], spec["c"][1]], [0, 0, 1]])
        cams.append(dict(K=K, dist=np.array(spec["dist"], float), R=R, t=t))

    os.makedirs(a.out, exist_ok=True)
    fs = cv2.FileStorage(os.path.join(a.out, "true.yaml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("camera_count", a.cameras)
    for i, c in enumerate(cams):
        fs.write(f"camera_{i}_K", c["K"])
        fs.write(f"camera_{i}_dist", c["dist"].reshape(1, 5))
        fs.write(f"camera_{i}_R", c["R"])
        fs.write(f"camera_{i}_t", c["t"].reshape(3, 1))
    fs.release()

    with open(os.path.join(a.out, "grid.csv"), "w") as f:
        f.write("frame,x,y,z\n")
        for k, p in enumerate(nodes):
            f.write(f"{k},{p[0]:.4f},{p[1]:.4f},{p[2]:.4f}\n")

    colour = np.array([0.55, 1.0, 0.45])  # a green-white LED, R G B gains
    xs = np.arange(W)
    ys = np.arange(H)
    truth_rows = []
    # Independent noise per image would dominate the run time; a pool of noise fields, each used
    # at a random circular shift, is as good for a centroid test and ten times faster.
    pool = [rng.standard_normal((H, W, 3), dtype=np.float32) * np.float32(a.noise_dn)
            for _ in range(6)]
    for i, c in enumerate(cams):
        d = os.path.join(a.out, f"cam{i}")
        os.makedirs(d, exist_ok=True)
        rvec, _ = cv2.Rodrigues(c["R"])
        px, _ = cv2.projectPoints(actual.reshape(-1, 1, 3), rvec, c["t"].reshape(3, 1), c["K"], c["dist"])
        px = px.reshape(-1, 2)
        depth = (actual @ c["R"].T + c["t"])[:, 2]
        for k in range(len(nodes)):
            img = np.roll(pool[rng.integers(len(pool))],
                          (int(rng.integers(H)), int(rng.integers(W))), axis=(0, 1)) + np.float32(8.0)
            u, v = px[k]
            inside = depth[k] > 0 and -0.5 <= u < W - 0.5 and -0.5 <= v < H - 0.5
            truth_rows.append((k, i, u if inside else math.nan, v if inside else math.nan))
            spots = [(u, v, 1.0)] if depth[k] > 0 else []
            if i == 0 and a.reflection_every and k % a.reflection_every == 1:
                spots.append((u + 37.0, v - 23.0, 0.9))
            for (su, sv, gain) in spots:
                if not (-20 < su < W + 20 and -20 < sv < H + 20):
                    continue
                # Pixel-integrated Gaussian: pixel j covers [j - 0.5, j + 0.5].
                s = a.sigma_px * math.sqrt(2.0)
                gx = 0.5 * (erf((xs + 0.5 - su) / s) - erf((xs - 0.5 - su) / s))
                gy = 0.5 * (erf((ys + 0.5 - sv) / s) - erf((ys - 0.5 - sv) / s))
                total = a.peak_dn * 2.0 * math.pi * a.sigma_px ** 2 * gain
                # Only the spot's neighbourhood: the rest is below a thousandth of a DN.
                x0, x1 = max(int(su) - 12, 0), min(int(su) + 13, W)
                y0, y1 = max(int(sv) - 12, 0), min(int(sv) + 13, H)
                if x0 >= x1 or y0 >= y1:
                    continue
                spot = np.outer(gy[y0:y1], gx[x0:x1]) * total
                img[y0:y1, x0:x1] += (spot[:, :, None] * colour[None, None, :]).astype(np.float32)
            hy, hx = rng.integers(0, H), rng.integers(0, W)
            img[hy, hx, :] = 255.0  # a hot pixel
            img = np.clip(np.rint(img), 0, 255).astype(np.uint8)
            if a.bayer:
                m = np.empty((H, W), np.uint8)
                m[0::2, 0::2] = img[0::2, 0::2, 0]
                m[0::2, 1::2] = img[0::2, 1::2, 1]
                m[1::2, 0::2] = img[1::2, 0::2, 1]
                m[1::2, 1::2] = img[1::2, 1::2, 2]
                m[hy, hx] = 255
                out = m
            else:
                out = img[:, :, ::-1]  # cv2 writes BGR
            cv2.imwrite(os.path.join(d, f"{k:04d}.png"), out, [cv2.IMWRITE_PNG_COMPRESSION, 1])
    with open(os.path.join(a.out, "truth.csv"), "w") as f:
        f.write("frame,camera,u_px,v_px\n")
        for r in truth_rows:
            f.write(f"{r[0]},{r[1]},{r[2]:.6f},{r[3]:.6f}\n")


if __name__ == "__main__":
    main()
