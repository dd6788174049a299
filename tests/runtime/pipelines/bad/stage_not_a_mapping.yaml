# expect: 4:11: stage 'source' must be a mapping
version: 1
stages:
  source: test_pose_source
