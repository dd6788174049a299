#!/usr/bin/python3
"""Writes the true synthetic cell (cv2.FileStorage, the rig calibration format):

  pipelines/rigs/cell-true.yaml       the demonstrator's two cameras as built
  pipelines/rigs/cell-true-4cam.yaml  the same plus the facing pair

The synthetic rig renders from these files; tracking never reads them. demonstrator.yaml is the
design of the rig (thesis §5.1); a real cell is never built exactly to its design. Here each camera
stands a few centimetres off its design position, is aimed a few centimetres off the workspace
centre and rolled by a fraction of a degree on its mount, and its lens has the distortion of an
8 mm C-mount lens on a 1/3" sensor: barrel distortion of 1-2 % at the image corner (k1 -0.09 ..
-0.16 with the k2, k3 that such lenses show), decentring (p1, p2) up to 1e-3, a principal point
several pixels off the sensor centre and fx, fy a few pixels apart. So a tracker needs a
calibration of this cell (thesis §4.2) to measure in it: the design file is off by millimetres.

The script checks, as make_demonstrator_rig.py does, that the whole workspace grown by the marker
radius projects inside every image, and that the distortion is monotonic out to the image corners
(a Brown model that folds back would put two directions on one pixel).

Usage: /usr/bin/python3 pipelines/rigs/make_cell_true.py [output_dir]
"""
import os
import sys

import cv2
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the pipelines folder
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_demonstrator_rig import CAMERAS, H, TARGET, W, check_coverage, look_at  # noqa: E402

# Per camera: offset of the centre from the design (mm), offset of the aim point (mm), roll on the
# mount (deg), fx, fy, cx, cy, k1 k2 p1 p2 k3.
AS_BUILT = [
    (np.array([23.0, -41.0, 17.0]), np.array([-18.0, 12.0, 9.0]), 0.35,
     1726.9, 1723.1, 521.7, 377.4, [-0.1412, 0.2087, 0.00063, -0.00041, -0.0914]),
    (np.array([-31.0, 28.0, -12.0]), np.array([21.0, -9.0, -14.0]), -0.28,
     1713.6, 1716.8, 503.2, 391.5, [-0.1187, 0.1322, -0.00072, 0.00088, -0.0385]),
    (np.array([-17.0, 36.0, 22.0]), np.array([11.0, 16.0, -7.0]), 0.21,
     1722.4, 1719.0, 517.9, 378.8, [-0.1563, 0.2461, 0.00049, 0.00057, -0.1208]),
    (np.array([27.0, -22.0, -19.0]), np.array([-14.0, -19.0, 12.0]), -0.41,
     1716.2, 1720.9, 507.1, 387.6, [-0.0934, 0.0871, -0.00035, -0.00066, -0.0117]),
]


def roll(R, deg):
    """R followed by a rotation about the optical axis (camera z)."""
    a = np.radians(deg)
    Rz = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return Rz @ R


def check_monotonic(K, d):
    """The distorted radius grows with the undistorted one out past the image corners."""
    corner = np.hypot(max(K[0, 2], W - K[0, 2]) / K[0, 0], max(K[1, 2], H - K[1, 2]) / K[1, 1])
    k1, k2, _, _, k3 = d
    r = np.linspace(0.0, 1.2 * corner, 2000)
    rd = r * (1 + k1 * r**2 + k2 * r**4 + k3 * r**6)
    assert (np.diff(rd) > 0).all(), "distortion folds back inside the image"
    return 100.0 * (k1 * corner**2 + k2 * corner**4 + k3 * corner**6)


def write(path, count):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("camera_count", count)
    for i in range(count):
        design_centre = CAMERAS[i][0]
        d_centre, d_aim, roll_deg, fx, fy, cx, cy, dist = AS_BUILT[i]
        c = design_centre + d_centre
        K = np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])
        d = np.array([dist])
        R = roll(look_at(c, TARGET + d_aim), roll_deg)
        t = (-R @ c).reshape(3, 1)
        px = check_coverage(K, d, R, t)
        corner_pct = check_monotonic(K, dist)
        fs.write("camera_%d_K" % i, K)
        fs.write("camera_%d_dist" % i, d)
        fs.write("camera_%d_R" % i, R)
        fs.write("camera_%d_t" % i, t)
        print("%s camera %d: workspace spans u %.0f..%.0f, v %.0f..%.0f px; radial distortion "
              "%.2f %% at the image corner" % (os.path.basename(path), i, px[:, 0].min(),
                                               px[:, 0].max(), px[:, 1].min(), px[:, 1].max(),
                                               corner_pct))
    fs.release()


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "pipelines/rigs"
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "cell-true.yaml"), 2)
    write(os.path.join(out, "cell-true-4cam.yaml"), 4)


if __name__ == "__main__":
    main()
