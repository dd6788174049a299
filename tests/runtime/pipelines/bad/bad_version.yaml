# expect: 2:10: unsupported pipeline version '2'
version: 2
stages:
  source: {plugin: test_pose_source}
