# expect: 5:1: YAML syntax error
version: 1
stages:
  source: {plugin: test_pose_source, count: [1, 2
