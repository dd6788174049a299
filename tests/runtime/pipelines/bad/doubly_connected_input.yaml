# expect: 11:7: duplicate key 'poses' in stage 'check' inputs
version: 1
resources: {marker: {kind: test_resource}}
stages:
  a: {plugin: test_pose_source}
  b: {plugin: test_pose_source}
  check:
    plugin: test_params
    inputs:
      poses: a.poses
      poses: b.poses
