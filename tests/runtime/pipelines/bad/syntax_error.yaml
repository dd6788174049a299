# expect: 5:1: YAML syntax error: end of sequence flow not found; the bracket opened at 4:45 is not closed
version: 1
stages:
  source: {plugin: test_pose_source, count: [1, 2
