# expect: 5:51: stage 'source' (test_pose_source) has no output 'pose'; did you mean 'poses'
version: 1
stages:
  source: {plugin: test_pose_source}
  acc: {plugin: test_accumulator, inputs: {poses: source.pose}}
