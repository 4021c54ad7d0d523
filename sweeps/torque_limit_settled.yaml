# Sect. 3.2.1 beyond the paper: the smallest torque limit the basic gait survives, started on
# its own settled walk (initial_state.posture: recorded) instead of the walking posture, so
# that the limit, not the start's transient, decides. Needs output/basic_gait.h5 (bash
# scripts/run.sh, or build/biped simulate configs/basic_gait.yaml -o output/basic_gait.h5);
# paths are from the working directory (run from the repository root). Each limit from four
# of its toe-offs (10-13, both stance legs twice): 20 x 4 = 80 walks, about 1 min on 2 cores.
#
#   build/biped sweep sweeps/torque_limit_settled.yaml -o output/torque_limit_settled.h5
description: "Sect. 3.2.1: |u| < limit for limit 60-250 N m, from the basic gait's toe-offs 10-13"
base: ../configs/basic_gait.yaml
set:
  initial_state.posture: recorded
  initial_state.recorded.file: output/basic_gait.h5
grid:
  controller.torque_limit: {from: 60, to: 250, step: 10}     # N m, every joint
  initial_state.recorded.toe_off: [10, 11, 12, 13]
store_trajectories: false
