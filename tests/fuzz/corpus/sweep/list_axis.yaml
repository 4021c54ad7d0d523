base: ../tests/data/sweep/base.yaml
grid:
  gait.step_length: [0.6, 0.7]
