# expect: 4:3: resource 'marker' (test_resource): cannot open
version: 1
resources:
  marker: {kind: test_resource, file: does/not/exist.yaml}
stages:
  source: {plugin: test_pose_source}
