# All errors of a file are reported at once, in reading order.
# expect: 12:12: must be [1, 10], got 0
# expect: 13:11: expected one of fast | precise, got 'slow'
# expect: 14:5: unknown parameter 'colour'
# expect: 16:18: unknown stage kind 'test_sinc'; did you mean 'test_sink'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check:
    plugin: test_params
    count: 0
    mode: slow
    colour: red
    inputs: {poses: source.poses}
  sink: {plugin: test_sinc, path: out.txt, inputs: {poses: check.poses}}
