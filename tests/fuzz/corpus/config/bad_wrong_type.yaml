# a string where a number is expected
body:
  mass: heavy
