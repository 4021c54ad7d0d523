# Segment overrides written BEFORE the body mass: they still apply after scaling.
body:
  segments:
    thigh:
      mass: 9
  mass: 70
joints:
  left_knee:
    stiffness: 50
    range: [-120, 5]
    stance: {stiffness: 1000}
  all_knees:
    damping: 2.5
