# expect: 4:45: parameter 'count' of stage 'source' (test_pose_source): expected an integer, got 'abc'
version: 1
stages:
  source: {plugin: test_pose_source, count: abc}
