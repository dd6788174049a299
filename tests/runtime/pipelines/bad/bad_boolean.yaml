# expect: 8:14: parameter 'enabled' of stage 'check' (test_params): expected true or false, got 'maybe'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    enabled: maybe
    inputs: {poses: source.poses}
