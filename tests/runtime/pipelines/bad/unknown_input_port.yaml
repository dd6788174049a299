# expect: 6:44: stage 'acc' (test_accumulator) has no input 'pose'; did you mean 'poses'
# expect: 6:3: input 'poses' (pose) is not connected
version: 1
stages:
  source: {plugin: test_pose_source}
  acc: {plugin: test_accumulator, inputs: {pose: source.poses}}
