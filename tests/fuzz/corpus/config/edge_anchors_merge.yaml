joints:
  all_hips: &j {stiffness: 3, range: [-20, 100]}
  all_knees: *j
  right_knee:
    <<: *j
