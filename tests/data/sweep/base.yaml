# The base config of the sweep tests (tests/sweep/): the basic gait of Sect. 3.1 walked for
# one cycle, so that a point costs a few CPU seconds at most whatever its outcome.
controller:
  type: qdmc
  sample_time: 0.03
  move_suppression: {hip: 1, knee: 1, ankle: 1, push_off_ankle: 0.2}
  torque_limit: 250
initial_state:
  posture: walking
  walking:
    stance_leg: right
    speed: 1.25
    stance_leg_angle: 15
    swing_thigh_angle: -15
    swing_knee_flexion: 40
    swing_knee_flexion_rate: 3
    swing_thigh_rate: 3
gait:
  step_length: 0.75
  push_off_speed: 1.25
  step_time: ~
  double_support_time: 0.17
  cycles: 1
