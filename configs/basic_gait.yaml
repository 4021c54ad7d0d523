# The paper's basic gait (Sect. 3.1): S 0.75 m, V_TO 1.25 m/s, double support 0.17 s; the
# step time T is reconstructed from them at the start of every swing (App. B). Objectives:
# Table C2 (the defaults of gait/gait_spec.cpp). Everything not listed keeps the defaults of
# configs/defaults.yaml (80 kg, 1.90 m, Table C1 joints, App. C contact, level ground).
#
#   build/biped simulate configs/basic_gait.yaml --json
#
# Status (see README "Walking"): from this start the controller walks 9 cycles (20 steps
# within 10 % of S) and falls on the 21st step. The start is the one of the 15 starts of
# scripts/walk_robustness.py (1.15-1.35 m/s x 13-17 deg) that walks furthest; the paper does
# not give its initial state. Over the 15 starts the mean is 4.4 good steps in a row and 6
# land 7 steps or more: the gait is not yet robust (README "Walking").
controller:
  type: qdmc
  sample_time: 0.03          # s (not given by the paper; see src/gait/gait_spec.hpp)
  # λ, Eq. 11b (not given by the paper). In double support the back leg's hip and knee get
  # 0.3: the paper's Table 2 has the back hip and knee doing half of the push-off's positive
  # work (17 + 17 of 71 J), which at λ = 1 never pays against the CoM-speed objective.
  move_suppression: {hip: 1, knee: 1, ankle: 1, push_off_hip: 0.3, push_off_knee: 0.3, push_off_ankle: 0.2}
  torque_limit: 250          # N m: a physiological bound, not the 60 N m experiment of 3.2.1
  # App. B re-run from the current CoM state at every swing sample: the swing's end follows
  # the body instead of a clock set at toe-off (the femur reference, from S, is unchanged)
  replan_swing: true
  push_off_min_horizon: 2    # samples: double support ends by the clock, its end point is held 2 ahead
initial_state:
  posture: walking           # start just after toe-off, moving forward (Sect. 3.1 "from
  walking:                   # initial conditions, a symmetric cyclic gait ... within one step")
    stance_leg: right
    speed: 1.35               # m/s (15-start grid: 1.15-1.35; this one walks furthest)
    stance_leg_angle: 17      # deg (grid 13-17)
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
  # Three objectives NOT in Table C2 (README "Walking"; 0 switches them off, as in the code's
  # defaults), each at the weight of Table C2's objectives of its phase: the back knee flexed
  # at the end of double support (human toe-off ≈ 40°), without which the swing starts with
  # the toe on the ground; the stance foot kept flat in the swing phase (as the paper's model
  # does), without which the stance ankle becomes a lever for the swing objectives; and the
  # swing ankle at App. B's posture (0°) at heel contact, without which the controller holds
  # it dorsiflexed and the foot lands at 45° and slaps down.
  back_knee_flexion_at_toe_off: 35   # deg
  back_knee_weight: 100              # γ per rad
  stance_foot_flat_weight: 100       # γ per rad
  swing_ankle_weight: 100            # γ per rad (reference: swing_ankle_at_contact, 0°)
