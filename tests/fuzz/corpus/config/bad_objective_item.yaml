gait:
  swing:
    objectives:
      - {output: swing_knee_bend, reference: reconstructed, weight: -1, type: endpoint, extra: 1}
      - trunk_angle
      - [1, 2]
  push_off:
    objectives: {output: trunk_angle}
