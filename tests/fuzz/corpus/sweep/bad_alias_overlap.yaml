base: ../tests/data/sweep/base.yaml
set:
  gait.cycles: &x [*x]
grid:
  gait: {step_length: [0.6]}
  gait.step_length: [0.6, 0.6]
