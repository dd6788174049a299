# expect: 4:20: unknown stage kind 'test_pose_sourc'; did you mean 'test_pose_source'
version: 1
stages:
  source: {plugin: test_pose_sourc}
