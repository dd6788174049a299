# expect: 8:11: expected one of fast | precise, got 'fastest'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    mode: fastest
    inputs: {poses: source.poses}
