# expect: 5:3: stage 'sink' (test_sink) needs parameter 'path' (path)
version: 1
stages:
  source: {plugin: test_pose_source}
  sink: {plugin: test_sink, inputs: {poses: source.poses}}
