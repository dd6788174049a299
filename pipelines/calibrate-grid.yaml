# Camera calibration of a real cell with its robot (thesis §4.2, §5.2.1). The robot carries one
# LED through a grid (pipelines/calibration-grid-program.yaml writes the program and grid.csv),
# stopping and flashing it at each node while every camera takes one image. This command shape is
# a contract:
#
#   mimic run pipelines/calibrate-grid.yaml --set source.paths=CAM0_GLOB,CAM1_GLOB[,...] \
#     --set grid.path=GRID.csv --set out.path=CALIB.yaml
#
# One glob per camera; image i of each camera's sorted glob shows the LED at the row `frame = i`
# of GRID.csv (header frame,x,y,z; mm in the robot base frame). Colour PNGs and single-channel raw
# Bayer PNGs are both read as they are (the channel count says which). A node a camera does not
# see (out of view, clipped by the border, two candidate spots) is skipped for that camera and
# reported by frame number.
#
# CALIB.yaml is the rig calibration file that tracking pipelines read (rig.calibration), with
# per camera the nodes used and the reprojection RMS and max; CALIB.report.txt beside it holds
# the evaluation on the held-out nodes (thesis Tables 5.1/5.2) for the thesis DLT, OpenCV's
# calibrateCamera and the final model, and the epipolar residual of every camera pair.
# See docs/calibration.md.
version: 1
description: grid capture (one LED per image) + grid.csv -> DLT -> bundle adjustment -> rig calibration
stages:
  source: {plugin: image_files, paths: []}
  grid:
    plugin: grid_calibration
    inputs: {frames: source.frames}
    path: grid.csv
    model: bundle        # dlt: the thesis' plain DLT, for comparison on the same capture
    holdout_every: 5     # every 5th node is kept out of the fit and evaluated
  out: {plugin: calibration_file, inputs: {calibration: grid.calibration}, path: calibration.yaml}
