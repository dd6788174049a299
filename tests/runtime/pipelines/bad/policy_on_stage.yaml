# expect: 5:74: 'policy' applies to sources only
version: 1
stages:
  source: {plugin: test_pose_source}
  acc: {plugin: test_accumulator, inputs: {poses: source.poses}, policy: block}
