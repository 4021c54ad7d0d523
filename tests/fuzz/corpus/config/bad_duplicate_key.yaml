# the same key twice in one map
body:
  mass: 70
  height: 1.8
  mass: 75
