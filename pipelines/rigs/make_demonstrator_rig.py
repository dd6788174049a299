#!/usr/bin/python3
"""Writes the demonstrator rig calibrations (thesis §5.1, Fig. 5.4 and 5.7) with OpenCV's
cv2.FileStorage, so that the files are by construction what any OpenCV user writes:

  pipelines/rigs/demonstrator.yaml       two cameras, 700 mm apart, toed in, on the +y side
  pipelines/rigs/demonstrator-4cam.yaml  the same pair plus a second pair facing it (-y side),
                                         the arrangement the thesis recommends in §5.2.1

World = robot base frame, mm. Workspace x in [700, 1700], y in [-500, 500], z in [0, 400]; the
cameras stand near y = 3000 mm (y is the stereo depth axis), 1200 mm above the floor, each aimed
at the workspace centre (1200, 0, 200), which toes them in by atan(350 / 3000) = 6.7 deg.
Sensors: 1024x768 CCD with 4.65 um pixels behind an 8 mm lens, so f = 1720 px; each camera gets a
slightly different focal length, principal point and a small Brown distortion, as a real
calibration would give. The script checks that the whole workspace, grown by the marker radius,
projects inside every image.

Usage: /usr/bin/python3 pipelines/rigs/make_demonstrator_rig.py [output_dir]
"""
import os
import sys

import cv2
import numpy as np

W, H = 1024, 768
TARGET = np.array([1200.0, 0.0, 200.0])
CAMERAS = [  # centre (mm), fx, fy, cx, cy, k1 k2 p1 p2 k3
    (np.array([850.0, 3000.0, 1200.0]), 1721.3, 1719.8, 515.2, 381.6,
     [-0.118, 0.162, 0.00041, -0.00027, -0.031]),
    (np.array([1550.0, 3000.0, 1200.0]), 1718.4, 1717.1, 508.9, 386.3,
     [-0.124, 0.171, -0.00033, 0.00052, -0.044]),
    # The second pair, facing the first from the -y side (demonstrator-4cam only).
    (np.array([1550.0, -3000.0, 1200.0]), 1720.2, 1718.9, 513.7, 383.1,
     [-0.121, 0.158, 0.00018, 0.00036, -0.027]),
    (np.array([850.0, -3000.0, 1200.0]), 1719.5, 1720.6, 510.4, 380.2,
     [-0.115, 0.149, -0.00047, -0.00021, -0.019]),
]


def look_at(centre, target):
    """camera_from_world rotation: z forward to the target, x right, y down (image v)."""
    forward = target - centre
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    return np.vstack([right, down, forward])


def check_coverage(K, d, R, t):
    margin = 50.0  # the marker radius
    pts = np.array([[x, y, z] for x in (700 - margin, 1700 + margin)
                    for y in (-500 - margin, 500 + margin) for z in (0 - margin, 400 + margin)])
    px, _ = cv2.projectPoints(pts, cv2.Rodrigues(R)[0], t, K, d)
    px = px.reshape(-1, 2)
    assert (px[:, 0] > 10).all() and (px[:, 0] < W - 10).all(), px
    assert (px[:, 1] > 10).all() and (px[:, 1] < H - 10).all(), px
    return px


def write(path, cams):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("camera_count", len(cams))
    for i, (c, fx, fy, cx, cy, dist) in enumerate(cams):
        K = np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])
        d = np.array([dist])
        R = look_at(c, TARGET)
        t = (-R @ c).reshape(3, 1)
        px = check_coverage(K, d, R, t)
        fs.write("camera_%d_K" % i, K)
        fs.write("camera_%d_dist" % i, d)
        fs.write("camera_%d_R" % i, R)
        fs.write("camera_%d_t" % i, t)
        print("%s camera %d: workspace spans u %.0f..%.0f, v %.0f..%.0f px"
              % (os.path.basename(path), i, px[:, 0].min(), px[:, 0].max(), px[:, 1].min(), px[:, 1].max()))
    fs.release()


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "pipelines/rigs"
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "demonstrator.yaml"), CAMERAS[:2])
    write(os.path.join(out, "demonstrator-4cam.yaml"), CAMERAS)


if __name__ == "__main__":
    main()
