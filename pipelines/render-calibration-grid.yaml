# The calibration grid capture of the synthetic cell (thesis §4.2, §5.2.1): the robot carries a
# single LED through the nodes of a 100 mm grid over its workspace (11 x 11 x 5 = 605 nodes), stops
# and flashes it at each; the cameras of the true cell (rigs/cell-true.yaml, which tracking never
# reads) take one image per node. Written, as a real capture would be:
#   <dir>/cam<i>/<frame, 6 digits>.png   one image per node; image k of each camera's sorted glob
#                                        is frame k of grid.csv (out-of-view nodes give dark images)
#   <dir>/grid.csv                       frame,x,y,z: the node the robot reports (mm, base frame)
#   <dir>/calibration-true.yaml          the true calibration, to compare an estimate with
#   <dir>/truth.csv                      where the LED really was (node + robot positioning error)
#
#   build/bin/mimic run pipelines/render-calibration-grid.yaml [--set frames.dir=DIR \
#     --set source.write_grid=DIR/grid.csv --set source.write_calibration=DIR/calibration-true.yaml \
#     --set truth.path=DIR/truth.csv] [--set source.robot_noise_mm=0.1] \
#     [--set source.calibration_led=red] [--set source.hot_pixels=20 --set source.lamp_spots=2] \
#     [--set true_rig.calibration=pipelines/rigs/cell-true-4cam.yaml]
#   build/bin/mimic run pipelines/calibrate-grid.yaml \
#     --set source.paths=DIR/cam0/*.png,DIR/cam1/*.png --set grid.path=DIR/grid.csv \
#     --set out.path=CALIB.yaml
# The default DIR is out/calibration-grid (beside pipelines/). The grid box and spacing are
# source.grid_min_mm, grid_max_mm and grid_spacing_mm (default: the robot resource's workspace).
version: 1
description: synthetic cell -> single-LED calibration grid capture (PNG per camera, grid.csv, true calibration)
resources:
  true_rig: {kind: rig_calibration, calibration: rigs/cell-true.yaml}
  # Only its LED radius is used: the calibration LED is a bare point source, not the marker.
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  source:
    plugin: synthetic_rig
    scenario: calibration_grid
    rig: true_rig
    policy: block
    write_grid: out/calibration-grid/grid.csv
    write_calibration: out/calibration-grid/calibration-true.yaml
  frames: {plugin: image_writer, inputs: {frames: source.frames}, dir: out/calibration-grid}
  truth: {plugin: poses_csv, inputs: {pose: source.truth}, path: out/calibration-grid/truth.csv}
