# a list of the wrong length (q has 9 entries)
initial_state:
  q: [0, 1.0, 0]
