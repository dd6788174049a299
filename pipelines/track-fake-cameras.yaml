# Live tracking without hardware: pipelines/track-cameras.yaml's chain on the simulated GigE
# Vision cameras of mimic-fake-cameras (docs/cameras.md). Start them first, in another terminal:
#
#   build/bin/mimic-fake-cameras --rig pipelines/rigs/demonstrator.yaml \
#     --marker pipelines/markers/dodecahedron20.yaml
#
# then track until Ctrl-C (poses.csv is complete when the run ends):
#
#   build/bin/mimic run pipelines/track-fake-cameras.yaml --set poses.path=poses.csv
#
# The simulators free-run at fps, starting their frames together on the realtime clock, as the
# synchronisation device would trigger real cameras; they stamp frames on one clock.
version: 1
description: fake GigE Vision cameras (mimic-fake-cameras) -> LED blobs -> epipolar matching -> marker pose -> CSV
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  cameras:
    plugin: aravis_camera
    policy: drop_oldest
    cameras: [Aravis-Fake-MIMIC0, Aravis-Fake-MIMIC1]
    rig: rig
    pixel_format: bayer_rggb8
    exposure_s: 0.003
    fps: 25
    trigger: free_run
    timeout_s: 1.0
    sync_tolerance_s: 0.01
    max_consecutive_lost: 25
    # Loopback transport (docs/cameras.md): a plain UDP socket, 16000-byte packets, no resend
    # requests (the simulator does not answer them), one clock for all cameras.
    packet_socket: false
    packet_size_bytes: 16000
    packet_resend: false
    shared_clock: true
  blobs: {plugin: led_blobs, inputs: {frames: cameras.frames}, rig: rig, marker: marker}
  candidates: {plugin: epipolar_matcher, inputs: {blobs: blobs.blobs}, rig: rig, marker: marker}
  pose: {plugin: marker_pose, inputs: {candidates: candidates.candidates}, rig: rig, marker: marker}
  poses: {plugin: poses_csv, inputs: {pose: pose.pose}, path: poses.csv}
