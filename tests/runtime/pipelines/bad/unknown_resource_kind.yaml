# expect: 5:18: resource 'marker': unknown resource kind 'test_resourc'; did you mean 'test_resource'
# expect: 8:3: needs a resource of kind 'test_resource'
version: 1
resources:
  marker: {kind: test_resourc}
stages:
  source: {plugin: test_pose_source}
  check: {plugin: test_params, inputs: {poses: source.poses}}
