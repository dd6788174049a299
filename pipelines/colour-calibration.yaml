# Colour calibration (thesis §5.2.2.1, Fig. 5.9): the marker sweeps the workspace with one colour
# lit at a time (the synthetic rig's colour_calibration scenario; with real cameras, a source that
# sends the same 'lit_colour' io events); per camera, the hue range of each colour becomes its
# class interval, written into a copy of the rig calibration. Overlapping classes (yellow and red)
# are reported as warnings. Use the result as the rig resource of a tracking pipeline.
#
#   mimic run pipelines/colour-calibration.yaml --set calibrate.output=/tmp/rig-colour.yaml
version: 1
description: per-camera colour classes from one-colour-at-a-time runs
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  source: {plugin: synthetic_rig, scenario: colour_calibration, rig: rig, marker: marker}
  detect: {plugin: led_blobs, inputs: {frames: source.frames}, rig: rig, marker: marker}
  calibrate:
    plugin: colour_calibration
    inputs: {blobs: detect.blobs, io: source.io}
    rig: rig
    marker: marker
    output: demonstrator-colour-calibrated.yaml
    samples_csv: colour-calibration-samples.csv
