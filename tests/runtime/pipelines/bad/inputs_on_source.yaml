# expect: 5:42: stage 'b' (test_pose_source) is a source and has no inputs
version: 1
stages:
  a: {plugin: test_pose_source}
  b: {plugin: test_pose_source, inputs: {poses: a.poses}}
