# expect: 4:1: unknown key 'stagse' at the top of the pipeline; did you mean 'stages'
# expect: 3:1: no 'stages' section
version: 1
stagse:
  source: {plugin: test_pose_source}
