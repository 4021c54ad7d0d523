base: ../tests/data/sweep/base.yaml
grid:
  gait.step_length: {from: 0.123456789012345678, to: 0.123456789012345679, step: 0.000000000000000001}
