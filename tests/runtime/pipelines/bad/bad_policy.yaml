# expect: 4:46: policy must be block (replay: lossless) or drop_oldest (live), got 'lossy'
version: 1
stages:
  source: {plugin: test_pose_source, policy: lossy}
