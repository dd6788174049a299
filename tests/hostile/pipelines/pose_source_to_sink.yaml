# A finite source (policy block) into a sink that writes at the end of the stream: a stop request
# cuts the input short, so nothing final may be written.
version: 1
stages:
  source: {plugin: test_pose_source, count: 100000, delay_ms: 0.05, policy: block}
  sink: {plugin: test_sink, inputs: {poses: source.poses}, path: poses.txt}
