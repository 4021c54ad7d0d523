description: two axes, set
base: ../tests/data/sweep/base.yaml
set:
  gait.cycles: 2
  joints: {all_knees: {damping: 2}}
  gait.step_time: ~
grid:
  gait.push_off_speed: {from: 1.0, to: 1.2, step: 0.1}
  initial_state.walking.stance_leg: [right, left]
store_trajectories: true
