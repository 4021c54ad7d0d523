# a number where a section is expected
joints:
  left_knee: 5
