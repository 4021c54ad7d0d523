base: ../tests/data/sweep/base.yaml
grid:
  gait.nope: [1, 2]
  body.mass: {from: 1, to: 0, step: 1}
