# expect: 5:3: a stage named 'marker' clashes with the resource of that name
version: 1
resources: {marker: {kind: test_resource}}
stages:
  marker: {plugin: test_pose_source}
