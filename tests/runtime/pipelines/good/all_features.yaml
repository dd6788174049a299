# Every feature of the format: description, resources, each parameter type, an integer where a
# real is expected, a bare stage name as input, queue capacity, a source policy, fan-out.
version: 1
description: all features
resources:
  marker: {kind: test_resource, value: 2}
  other: {kind: test_resource, value: 50}
stages:
  source:
    plugin: test_pose_source
    policy: block
    count: 5
    rate_hz: 25
  check:
    plugin: test_params
    inputs: {poses: source}
    queue: 4
    enabled: false
    count: 10
    radius_mm: 50
    label: hello
    file: data/some.csv
    mode: precise
    names: [a, b]
    globs: [cam0/*.png, cam1/*.png]
    box_mm: [700, 1700.5]
    marker: other
  acc: {plugin: test_accumulator, inputs: {poses: check.poses}}
  sink: {plugin: test_sink, path: out.txt, inputs: {trajectory: acc.trajectory, poses: source.poses}}
