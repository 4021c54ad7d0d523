base: ../configs/passive_drop.yaml
grid:
  body.mass: [70, 80]
