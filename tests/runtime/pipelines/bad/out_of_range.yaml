# expect: 8:16: parameter 'radius_mm' of stage 'check' (test_params) must be [1, 1000] mm, got 5000
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    radius_mm: 5000
    inputs: {poses: source.poses}
