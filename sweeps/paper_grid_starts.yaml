# The grid of Sect. 3.3.2 (sweeps/paper_grid.yaml: S 0.50-0.85 m x V_TO 0.8-1.5 m/s), walked
# from five walking starts each (initial_state.walking.speed 1.175-1.375 m/s, around the basic
# gait's own 1.275 m/s, inside the 169-start ensemble; README "Walking": one walk is one sample
# of a chaotic closed loop), so that the analysis can average each point over its starts:
# 8 x 36 x 5 = 1440 walks. Its 1.275 m/s replicate is sweeps/paper_grid.yaml.
#
#   build/biped sweep sweeps/paper_grid_starts.yaml -o output/paper_grid_starts.h5     # ~14 min on 2 cores
#   build/biped analyze output/paper_grid_starts.h5 --replicates initial_state.walking.speed
#   /usr/bin/python3 scripts/plot_sweep.py output/paper_grid_starts.h5
description: "Sect. 3.3.2, Figs. 15-18 averaged over 5 starts: S 0.50-0.85 m (0.01) x V_TO 0.8-1.5 m/s (0.1) x start speed 1.175-1.375 m/s"
base: ../configs/basic_gait.yaml
grid:
  gait.push_off_speed: {from: 0.8, to: 1.5, step: 0.1}          # m/s (V_TO)
  gait.step_length: {from: 0.50, to: 0.85, step: 0.01}          # m (S)
  initial_state.walking.speed: {from: 1.175, to: 1.375, step: 0.05}  # m/s, the replicates (1.275: the basic gait's own start)
store_trajectories: false
