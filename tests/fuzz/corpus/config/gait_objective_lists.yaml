gait:
  swing:
    objectives:
      - {output: swing_shank_angle, reference: 0, weight: 2000, type: end_point}
      - {output: swing_thigh_angle, reference: reconstructed, weight: 2000, type: end_point}
      - output: trunk_angle
        reference: trunk
        weight: 200
        type: continuous
    limits:
      - {output: swing_heel_height, min: 0.01, max: ~, from: 0.15, to: 0.6}
  push_off:
    objectives: []
    limits: ~
controller:
  iterations: 2
  replan_swing: true
  step_response: nonlinear
