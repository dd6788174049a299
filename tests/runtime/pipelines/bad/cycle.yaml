# expect: 5:3: the stages form a cycle
version: 1
resources: {marker: {kind: test_resource}}
stages:
  a: {plugin: test_params, inputs: {poses: b.poses}}
  b: {plugin: test_params, inputs: {poses: a.poses}}
