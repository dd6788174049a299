# expect: 8:5: unknown parameter 'radius_m' for stage 'check' (test_params); did you mean 'radius_mm'
version: 1
resources:
  marker: {kind: test_resource}
stages:
  source: {plugin: test_pose_source}
  check:
    radius_m: 3
    plugin: test_params
    inputs: {poses: source.poses}
