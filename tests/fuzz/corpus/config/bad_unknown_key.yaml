# unknown key with a near miss: stifness
joints:
  left_knee:
    stifness: 50
