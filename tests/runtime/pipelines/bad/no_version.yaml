# expect: 2:1: no 'version: 1'
stages:
  source: {plugin: test_pose_source}
