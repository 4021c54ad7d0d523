# Sect. 3.2.2, its closing remark: the passive left ankle of configs/passive_ankle.yaml (K 173,
# D 0.88), but with T and V_TO commanded instead of S and V_TO: T 0.42 s (the basic gait's
# step time, Sect. 3.1) and V_TO 1.25 m/s; S is reconstructed at every double support. Paper:
# "if for example T and V_TO are supplied, a symmetric step time and an asymmetric step length
# are expected" (no figures given).
#
# It is configs/basic_gait.yaml with only what the experiment changes (marked CHANGED);
# scripts/reproduce.sh runs it and compares it with the paper (output/reproduction.md).
#
#   build/biped simulate configs/passive_ankle_T_V.yaml --json
joints:                      # CHANGED
  left_ankle:                # passive: no active torque, a linear spring and damper (Sect. 3.2.2)
    actuated: false
    stiffness: 173           # N m/rad
    damping: 0.88            # N m s/rad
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
  step_length: ~             # CHANGED: reconstructed (App. B)
  push_off_speed: 1.25       # m/s (V_TO)
  step_time: 0.42           # s (T): CHANGED: the basic gait's reconstructed T (Sect. 3.1)
  double_support_time: 0.17  # s
  trunk_angle: 0             # deg
  cycles: 10
  # Two objectives NOT in Table C2 (README "Walking"; 0 switches them off, as in the code's
  # defaults): the back knee flexed at the end of double support (human toe-off ≈ 40°),
  # without which the swing starts with the toe on the ground; and the stance foot kept flat
  # in the swing phase (as the paper's model does), without which the stance ankle becomes a
  # lever for the swing objectives and the foot rocks on its heel. With both, the walk goes
  # from two steps to five before it falls.
  back_knee_flexion_at_toe_off: 35   # deg
  back_knee_weight: 300              # γ per rad
  stance_foot_flat_weight: 300       # γ per rad
