# Tracking from recorded image files. This command shape is a contract:
#
#   mimic run pipelines/track-files.yaml --set source.paths=CAM0_GLOB,CAM1_GLOB \
#     --set rig.calibration=CALIB.yaml --set out.path=POSES.csv [--set marker.file=MARKER.yaml]
#
# One glob per camera, in the order of the calibration's cameras (the camera count follows the
# number of globs and must equal the calibration's camera_count). Images are
# read as the files say: colour files as RGB, single-channel files as raw Bayer (RGGB unless
# `--set source.bayer_pattern=bggr`, grbg or gbrg).
version: 1
description: image files + calibration -> LED blobs -> epipolar matching -> marker pose -> CSV
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  source: {plugin: image_files, paths: [], rig: rig}
  detect: {plugin: led_blobs, inputs: {frames: source.frames}, rig: rig, marker: marker}
  match: {plugin: epipolar_matcher, inputs: {blobs: detect.blobs}, rig: rig, marker: marker}
  pose: {plugin: marker_pose, inputs: {candidates: match.candidates}, rig: rig, marker: marker}
  out: {plugin: poses_csv, inputs: {pose: pose.pose}, path: poses.csv}
