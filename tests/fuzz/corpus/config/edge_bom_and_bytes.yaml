body:
  mass: 70
  height: "\x00\u2028"
  ÿþ: 1
