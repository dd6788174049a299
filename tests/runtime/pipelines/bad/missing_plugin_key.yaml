# expect: 4:3: stage 'source' has no 'plugin' key
version: 1
stages:
  source: {count: 3}
