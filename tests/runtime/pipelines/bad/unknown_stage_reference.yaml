# expect: 5:51: input 'poses' names unknown stage 'sourc'; did you mean 'source'
version: 1
stages:
  source: {plugin: test_pose_source}
  acc: {plugin: test_accumulator, inputs: {poses: sourc.poses}}
