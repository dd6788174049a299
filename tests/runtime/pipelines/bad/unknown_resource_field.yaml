# expect: 4:33: unknown parameter 'valu' for resource 'marker' (test_resource); did you mean 'value'
version: 1
resources:
  marker: {kind: test_resource, valu: 3}
stages:
  source: {plugin: test_pose_source}
