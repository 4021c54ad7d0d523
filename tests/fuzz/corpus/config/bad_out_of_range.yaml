# an out-of-range value
joints:
  left_knee:
    stiffness: -5
