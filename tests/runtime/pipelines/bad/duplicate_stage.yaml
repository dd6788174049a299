# expect: 5:3: duplicate key 'source' in 'stages'
version: 1
stages:
  source: {plugin: test_pose_source}
  source: {plugin: test_frame_source}
