base: ../tests/data/sweep/base.yaml
base: x
grid: {}
