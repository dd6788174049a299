# expect: 8:17: expected a real number in the list, got 'x'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    box_mm: [0, x]
    inputs: {poses: source.poses}
