# expect: 2:1: must be a mapping
- version
- stages
