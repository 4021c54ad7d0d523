base: ../tests/data/sweep/base.yaml
grid:
  gait.step_length: {from: 0.5, to: 0.85, step: 0.35}
  body.mass: {from: 6e1, to: 8.0e+1, step: 1e1}
