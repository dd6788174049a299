# expect: 6:74: parameter 'radius_mm' of stage 'check' (test_params): expected a finite real number (mm), got 'fifty'
version: 1
resources: {marker: {kind: test_resource}}
stages:
  source: {plugin: test_pose_source}
  check: {plugin: test_params, inputs: {poses: source.poses}, radius_mm: fifty}
