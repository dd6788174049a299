# expect: 5:46: packet-type mismatch: source.poses carries 'pose' but input 'frames' of stage 'slow' (test_slow) expects 'frames'
version: 1
stages:
  source: {plugin: test_pose_source}
  slow: {plugin: test_slow, inputs: {frames: source.poses}}
