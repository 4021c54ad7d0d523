body:
  mass: 80
  height: 1.9
  segments:
  foot:
joints:
  right_hip:
    actuated: true
    stiffness: 5
    damping: 4
    neutral: 0
    range: [-30, 120]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
  right_knee:
    actuated: true
    stiffness: 35
    damping: 3
    neutral: 0
    range: [-140, 0]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
  right_ankle:
    actuated: true
    stiffness: 58
    damping: 1.32
    neutral: 0
    range: [-35, 30]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
  left_hip:
    actuated: true
    stiffness: 5
    damping: 4
    neutral: 0
    range: [-30, 120]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
  left_knee:
    actuated: true
    stiffness: 35
    damping: 3
    neutral: 0
    range: [-140, 0]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
  left_ankle:
    actuated: true
    stiffness: 58
    damping: 1.32
    neutral: 0
    range: [-35, 30]
    stop_stiffness: 5000
    stop_smoothing: 2
    stance: ~
contact:
  stiffness_x: 100000
  stiffness_y: 1000000
  damping_x: 1000
  damping_y: 10000
  friction: 0.5
  enabled: true
ground:
  slope: 0
physics:
  gravity: 9.81
  joint_damping: true
  joint_stops: true
integrator:
  relative_tolerance: 1.0e-06
  absolute_tolerance: 1.0e-08
  max_step: 0
  max_steps_per_call: 20000
  max_events_per_call: 200
simulation:
  duration: 1
  record_rate: 500
initial_state:
  posture: standing
  drop_height: 0
  q: ~
  qdot: [0, 0, 0, 0, 0, 0, 0, 0, 0]
  walking:
    stance_leg: right
    speed: 1.25
    stance_leg_angle: 15
    swing_thigh_angle: -15
    swing_knee_flexion: 40
    swing_foot_angle: -30
    swing_thigh_rate: 3
    swing_knee_flexion_rate: 3
    trunk_angle: 0
    penetration: 0.0002
controller:
  type: none
  sample_time: 0.03
  move_suppression:
    hip: 1
    knee: 1
    ankle: 1
    push_off_ankle: 0.2
  min_horizon: 3
  torque_limit: 250
  move_limit: 10000
  move_blocks: 0
  stance_force_limits: true
  min_normal_force: 0
  back_heel_force_limit: false
  push_off_on_ball: true
  relax_swing_leg_at_toe_off: true
  clearance:
    height: 0.01
    start_fraction: 0.15
    active_fraction: 0.6
  prediction:
    relative_tolerance: 1.0e-06
    absolute_tolerance: 1.0e-08
    max_step: 0
    max_steps_per_call: 20000
    max_events_per_call: 200
gait:
  step_length: ~
  step_time: ~
  push_off_speed: ~
  right:
    step_length: 0.75
    step_time: ~
    push_off_speed: 1.25
  left:
    step_length: 0.75
    step_time: ~
    push_off_speed: 1.25
  double_support_time: 0.17
  trunk_angle: 0
  cycles: 10
  swing_knee_flexion_at_contact: 4
  swing_ankle_at_contact: 0
