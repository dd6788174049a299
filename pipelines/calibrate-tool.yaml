# Tool-tip calibration by pivoting (see docs/tool-calibration.md). The command shape is a
# contract:
#   mimic run pipelines/calibrate-tool.yaml --set source.path=POSES.csv --set out.path=TOOL.yaml
# POSES.csv is the tracker's pose CSV (frame,t,x,y,z,qw,qx,qy,qz,status; only `ok` rows are used)
# recorded while the tool's tip stays in a fixed divot and the tool is tilted about it. TOOL.yaml
# receives tip_mm (the tip in the marker frame), pivot_mm (the divot in the base frame), rms_mm
# and poses_used; give it to the robot resource as `tool_file: TOOL.yaml`.
# The shipped recording is synthetic (tip at [8.5, -12, -165] mm in the marker frame, divot at
# [1150, 80, 120] mm, 0.1 mm tracking noise, tilts up to 30 deg); regenerate it with
#   /usr/bin/python3 tests/tool_calibration/make_pivot_poses.py pipelines/data/pivot_poses.csv \
#     /dev/null --seed 7
version: 1
stages:
  source: {plugin: pose_csv, path: data/pivot_poses.csv}
  out: {plugin: pivot_calibration, inputs: {poses: source.poses}, path: out/TOOL.yaml}
