# A live source (policy drop_oldest) into a sink that writes at the end of the stream: a stop
# request is the normal end of the demonstration, so the sink writes what it received.
version: 1
stages:
  source: {plugin: test_pose_source, count: 100000, delay_ms: 0.05, policy: drop_oldest}
  sink: {plugin: test_sink, inputs: {poses: source.poses}, path: poses.txt}
