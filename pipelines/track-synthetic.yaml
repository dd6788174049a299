# Tracking on the synthetic rig: rendered frames -> LED blobs -> epipolar
# matching -> marker pose (method model) -> poses.csv, the thesis method (sphere fit, stars, Kabsch,
# refine off) on the same candidates ->
# poses-thesis.csv, and the true poses in truth.csv, for
#   mimic-accuracy truth.csv poses.csv        (and poses-thesis.csv)
#
#   build/bin/mimic run pipelines/track-synthetic.yaml --set out.path=poses.csv \
#     --set out_thesis.path=poses-thesis.csv --set truth.path=truth.csv \
#     [--set source.scenario=grid|orientations|spray] \
#     [--set rig.calibration=pipelines/rigs/demonstrator-4cam-estimated.yaml \
#      --set true_rig.calibration=pipelines/rigs/cell-true-4cam.yaml]
# (paths given with --set resolve against the current directory, those in this file against its
# folder).
version: 1
description: synthetic rig -> LED blobs -> epipolar matching -> marker pose -> CSV (+ true poses)
resources:
  # What tracking reads: the calibration estimated from the synthetic grid capture
  # (rigs/make_estimated_rig.sh); --set rig.calibration=pipelines/rigs/cell-true.yaml tracks with
  # the truth instead, the limit an estimate is compared with.
  rig: {kind: rig_calibration, calibration: rigs/demonstrator-estimated.yaml}
  # What the synthetic rig films: the true cell.
  true_rig: {kind: rig_calibration, calibration: rigs/cell-true.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  source: {plugin: synthetic_rig, scenario: spray, rig: true_rig, marker: marker}
  detect: {plugin: led_blobs, inputs: {frames: source.frames}, rig: rig, marker: marker}
  match: {plugin: epipolar_matcher, inputs: {blobs: detect.blobs}, rig: rig, marker: marker}
  pose: {plugin: marker_pose, inputs: {candidates: match.candidates}, rig: rig, marker: marker}
  pose_thesis:
    plugin: marker_pose
    inputs: {candidates: match.candidates}
    method: thesis
    refine: false
    rig: rig
    marker: marker
  out: {plugin: poses_csv, inputs: {pose: pose.pose}, path: poses.csv}
  out_thesis: {plugin: poses_csv, inputs: {pose: pose_thesis.pose}, path: poses-thesis.csv}
  truth: {plugin: poses_csv, inputs: {pose: source.truth}, path: truth.csv}
