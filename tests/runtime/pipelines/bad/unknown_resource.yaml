# expect: 8:13: parameter 'marker' of stage 'check' (test_params): unknown resource 'nope'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    marker: nope
    inputs: {poses: source.poses}
