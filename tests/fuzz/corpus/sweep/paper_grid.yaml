# The grid of Sect. 3.3.2 (Figs. 15-18): step length S from 0.50 m to 0.85 m in steps of
# 0.01 m, at every push-off speed V_TO = 0.8, 0.9, ..., 1.5 m/s: 8 × 36 = 288 walks of the
# basic gait (configs/basic_gait.yaml: double support 0.17 s, T reconstructed from S and V_TO
# by App. B). Points are ordered V_TO-major: point p has V_TO index p / 36, S index p % 36.
#
#   build/biped sweep sweeps/paper_grid.yaml -o output/paper_grid.h5      # --resume after a stop
#   build/biped analyze output/paper_grid.h5
#   /usr/bin/python3 scripts/plot_sweep.py output/paper_grid.h5           # Figs. 15-18 in output/
description: "Sect. 3.3.2, Figs. 15-18: S 0.50-0.85 m (0.01) x V_TO 0.8-1.5 m/s (0.1)"
base: ../configs/basic_gait.yaml
grid:
  gait.push_off_speed: {from: 0.8, to: 1.5, step: 0.1}     # m/s (V_TO)
  gait.step_length: {from: 0.50, to: 0.85, step: 0.01}     # m (S)
store_trajectories: false
