# The paper's basic gait (Sect. 3.1): S 0.75 m, V_TO 1.25 m/s, double support 0.17 s; the
# step time T is reconstructed from them at the start of every swing (App. B). Objectives:
# Table C2 (the defaults of gait/gait_spec.cpp). Everything not listed keeps the defaults of
# configs/defaults.yaml (80 kg, 1.90 m, Table C1 joints, App. C contact, level ground).
#
#   build/biped simulate configs/basic_gait.yaml --json
#
# Status (see README "Walking"): the controller walks the first step to within a few
# per cent of the commanded step length, then the gait diverges and the biped falls.
controller:
  type: qdmc
  sample_time: 0.03          # s (not given by the paper; see src/gait/gait_spec.hpp)
  move_suppression: {hip: 1, knee: 1, ankle: 1, push_off_ankle: 0.2}   # λ, Eq. 11b (not given by the paper)
  torque_limit: 250          # N m: a physiological bound, not the 60 N m experiment of 3.2.1
initial_state:
  posture: walking           # start just after toe-off, moving forward (Sect. 3.1 "from
  walking:                   # initial conditions, a symmetric cyclic gait ... within one step")
    stance_leg: right
    speed: 1.25
    stance_leg_angle: 15
    swing_thigh_angle: -15
    swing_knee_flexion: 40
    swing_knee_flexion_rate: 3
    swing_thigh_rate: 3
gait:
  step_length: 0.75          # m (S)
  push_off_speed: 1.25       # m/s (V_TO)
  step_time: ~               # reconstructed
  double_support_time: 0.17  # s
  trunk_angle: 0             # deg
  cycles: 10
