body:
  mass: 70
  mass: 71
body: {}
