# an element of a list that is not a number
initial_state:
  qdot: [0, 0, 0, 0, fast, 0, 0, 0, 0]
