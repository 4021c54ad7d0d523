# range with min >= max
joints:
  right_hip:
    range: [120, -30]
