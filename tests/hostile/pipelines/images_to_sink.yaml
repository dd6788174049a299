# Image files checked against the rig calibration they are for (two cameras, 1024 x 768), into a
# sink that lists the frame sets it received.
version: 1
resources:
  rig: {kind: rig_calibration, calibration: ../../../pipelines/rigs/demonstrator.yaml}
stages:
  source: {plugin: image_files, paths: [], rig: rig}
  sink: {plugin: test_sink, inputs: {frames: source.frames}, path: frames.txt}
