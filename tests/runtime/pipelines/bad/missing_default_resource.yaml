# expect: 5:3: needs a resource of kind 'test_resource' (parameter 'marker', default 'marker')
version: 1
stages:
  source: {plugin: test_pose_source}
  check: {plugin: test_params, inputs: {poses: source.poses}}
