# A small S × V_TO sweep for a first look (about a minute on 2 cores): 6 push-off speeds ×
# 5 step lengths = 30 walks of the basic gait, 4 cycles each (the first, the start-up, is
# left out of the means). The whole grid of the paper is sweeps/paper_grid.yaml.
#
#   build/biped sweep sweeps/small.yaml                 # → output/small.h5
#   build/biped analyze output/small.h5
#   /usr/bin/python3 scripts/plot_sweep.py output/small.h5
description: "small S x V_TO grid (6 x 5 points, 4 cycles)"
base: ../configs/basic_gait.yaml
set:
  gait.cycles: 4
grid:
  gait.push_off_speed: {from: 0.9, to: 1.4, step: 0.1}     # m/s (V_TO)
  gait.step_length: {from: 0.60, to: 0.80, step: 0.05}     # m (S)
store_trajectories: false
