# Live tracking with the real cameras (thesis §3.3.4, §5.1): two synchronised 1024x768 colour
# cameras, hardware-triggered at 25 fps by the synchronisation device on Line1, 3 ms exposure
# (the LED flash), raw Bayer RGGB. Marker poses go to poses.csv (mm, s).
#
#   build/bin/mimic run pipelines/track-cameras.yaml \
#     --set cameras.cameras=Basler-21234567,Basler-21234568 --set poses.path=poses.csv
#
# `cameras` lists the Aravis device ids (`arv-tool-0.8` prints them) in the order of the rig
# calibration; left empty, the first two cameras Aravis finds are used. The rig calibration must
# be the one of these cameras (rigs/demonstrator.yaml is the simulated demonstrator's).
# Without a camera: pipelines/track-fake-cameras.yaml runs this chain on the simulated GigE
# cameras of mimic-fake-cameras (docs/cameras.md), which show the marker. Aravis's in-process
# simulator can stand in too (it shows a ramp): --set cameras.fake=true --set cameras.trigger=software
# The synchronisation device (docs/sync-device.md) on `io.port` triggers the cameras and flashes the
# marker; its inputs (the spray gun's trigger) are the demonstration's I/O, written to io.csv on
# the frames' clock. Without the board, `build/bin/mimic-sync-sim --link /tmp/ttySYNC` stands in:
#   --set io.port=/tmp/ttySYNC
# Frames without a device trigger, and triggers without a frame, are counted and reported.
# Stop with Ctrl-C: the source ends, every stage finishes and the CSV is complete.
version: 1
description: real cameras (Aravis) -> LED blobs -> epipolar matching -> marker pose -> CSV
resources:
  rig: {kind: rig_calibration, calibration: rigs/demonstrator.yaml}
  marker: {kind: marker_model, file: markers/dodecahedron20.yaml}
stages:
  cameras:
    plugin: aravis_camera
    # A slow consumer must not stall the cameras' buffers: drop the oldest set instead.
    policy: drop_oldest
    cameras: []
    # The cameras must deliver the calibration's image size (1024x768 for the demonstrator).
    rig: rig
    pixel_format: bayer_rggb8
    exposure_s: 0.003
    fps: 25
    trigger: hardware
    trigger_source: Line1
    timeout_s: 1.0
    sync_tolerance_s: 0.01
    max_consecutive_lost: 25
  blobs: {plugin: led_blobs, inputs: {frames: cameras.frames}, rig: rig, marker: marker}
  candidates: {plugin: epipolar_matcher, inputs: {blobs: blobs.blobs}, rig: rig, marker: marker}
  pose: {plugin: marker_pose, inputs: {candidates: candidates.candidates}, rig: rig, marker: marker}
  poses: {plugin: poses_csv, inputs: {pose: pose.pose}, path: poses.csv}
  io: {plugin: sync_serial, port: /dev/ttyACM0, rate_hz: 25, strobe_width_s: 0.003, start_delay_s: 2}
  sync:
    plugin: sync_frames
    inputs: {frames: cameras.frames, ticks: io.ticks, events: io.events}
    path: io.csv
