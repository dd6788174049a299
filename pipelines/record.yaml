# One command for the operator: live cameras -> tracking, every take recorded into one SQLite file
# in takes/ (docs/recording.md) and every pose published live over MQTT.
#
#   build/bin/mimic run pipelines/record.yaml --set recorder.note='door panel, left side' \
#     [--set cameras.cameras=Basler-21234567,Basler-21234568] [--set live.host=broker.local]
#
# Ctrl-C ends the take cleanly, and so does the message `stop` on the MQTT topic mimic/control
# (mosquitto_pub -t mimic/control -m stop). `mimic takes takes/` lists the takes; a take becomes
# a program with pipelines/program-from-recording.yaml. The broker's credentials come from the
# environment (MIMIC_MQTT_USERNAME, MIMIC_MQTT_PASSWORD) or --set live.credentials_file=FILE,
# never from this file. --set recorder.images=true also keeps the frames' pixels (large).
# Without cameras: --set cameras.plugin=synthetic_rig renders the demonstrator's spray pass.
version: 1
description: cameras -> LED blobs -> matching -> pose -> take recorder (SQLite) + MQTT stream
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  # As in track-cameras.yaml (25 fps, 3 ms exposure, raw Bayer); only the keys that a stand-in
  # source (synthetic_rig) shares are written here, the rest are the camera stage's defaults.
  cameras: {plugin: aravis_camera, policy: drop_oldest, fps: 25, exposure_s: 0.003}
  blobs: {plugin: led_blobs, inputs: {frames: cameras.frames}, rig: rig, marker: marker}
  candidates: {plugin: epipolar_matcher, inputs: {blobs: blobs.blobs}, rig: rig, marker: marker}
  pose: {plugin: marker_pose, inputs: {candidates: candidates.candidates}, rig: rig, marker: marker}
  recorder:
    plugin: recorder
    inputs: {frames: cameras.frames, blobs: blobs.blobs, pose: pose.pose}
    dir: takes
  live: {plugin: mqtt_poses, inputs: {pose: pose.pose}, topic: mimic/poses, qos: 0}
