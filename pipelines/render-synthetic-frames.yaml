# Renders a synthetic demonstration to disk: per-camera PNG sequences (raw Bayer RGGB by default;
# frame k is image k of each camera's sorted glob), the true calibration and the true poses, i.e. a
# recording that track-files.yaml reads back like one from real cameras:
#
#   build/bin/mimic run pipelines/render-synthetic-frames.yaml --set frames.dir=rec \
#     --set source.write_calibration=rec/calibration.yaml --set truth.path=rec/truth.csv \
#     [--set source.scenario=grid|orientations|colour_calibration] [--set source.frame_count=100] \
#     [--set rig.calibration=pipelines/rigs/cell-true.yaml] \
#     [--set marker.file=pipelines/markers/dodecahedron20-narrow.yaml]
#   build/bin/mimic run pipelines/track-files.yaml \
#     --set source.paths=rec/cam0/*.png,rec/cam1/*.png --set rig.calibration=rec/calibration.yaml
#
# The calibration grid capture (one LED carried through the robot's workspace, and its grid.csv):
#   ... --set source.scenario=calibration_grid --set source.write_grid=rec/grid.csv
# (render-calibration-grid.yaml does the same from the true cell, rigs/cell-true.yaml).
version: 1
description: synthetic rig -> PNG sequences + true calibration + true poses
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  source: {plugin: synthetic_rig, scenario: spray, rig: rig, marker: marker}
  frames: {plugin: image_writer, inputs: {frames: source.frames}, dir: rec}
  truth: {plugin: poses_csv, inputs: {pose: source.truth}, path: rec/truth.csv}
