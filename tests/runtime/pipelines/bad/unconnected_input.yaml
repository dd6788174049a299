# expect: 6:3: input 'poses' (pose) is not connected
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check: {plugin: test_params}
