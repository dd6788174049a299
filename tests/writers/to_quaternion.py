"""Independent reference for tests/writers: converts the orientations that the writers put in
robot files back to quaternions with scipy.spatial.transform.Rotation.

Input file, one orientation per line:  <kind> a b c [d]
  xyz_deg  rx ry rz      MOTOMAN Rx,Ry,Rz and Fanuc W,P,R: fixed axes x, y, z (scipy "xyz")
  kuka_deg a b c         KUKA A,B,C: intrinsic Z, Y', X'' (scipy "ZYX")
  rotvec   rx ry rz      UR rotation vector in radians
  quat     w x y z       ABB [q1,q2,q3,q4]
Output, one line per input line: w x y z (scalar first). Run with /usr/bin/python3.
"""
import sys

from scipy.spatial.transform import Rotation as Rot

for line in open(sys.argv[1]):
    f = line.split()
    if not f:
        continue
    kind, v = f[0], [float(x) for x in f[1:]]
    if kind == "xyz_deg":
        r = Rot.from_euler("xyz", v, degrees=True)
    elif kind == "kuka_deg":
        r = Rot.from_euler("ZYX", v, degrees=True)
    elif kind == "rotvec":
        r = Rot.from_rotvec(v)
    elif kind == "quat":
        r = Rot.from_quat([v[1], v[2], v[3], v[0]])
    else:
        raise SystemExit("unknown kind " + kind)
    x, y, z, w = r.as_quat()
    print(f"{w:.17g} {x:.17g} {y:.17g} {z:.17g}")
