# Sect. 3.2.2, its closing remark: the passive left ankle of configs/passive_ankle.yaml (K 173,
# D 0.88), but with T and V_TO commanded instead of S and V_TO: T 0.42 s (the basic gait's
# step time, Sect. 3.1) and V_TO 1.25 m/s; S is reconstructed at every double support. Paper:
# "if for example T and V_TO are supplied, a symmetric step time and an asymmetric step length
# are expected" (no figures given).
#
# It is configs/basic_gait.yaml with only what the experiment changes (marked CHANGED),
# from session 4's walking start (1.25 m/s; the basic gait's is 1.275 since session 9);
# scripts/reproduce.sh runs it and compares it with the paper (output/reproduction.md).
#
#   build/biped simulate configs/passive_ankle_T_V.yaml --json
joints:                      # CHANGED
  left_ankle:                # passive: no active torque, a linear spring and damper (Sect. 3.2.2)
    actuated: false
    stiffness: 173           # N m/rad
    damping: 0.88            # N m s/rad
physics:
  riener_edrich: all         # as configs/basic_gait.yaml (session 23)
controller:
  type: qdmc
  sample_time: 0.015         # s (not given by the paper): README "Walking", 49 starts: 0.01 4.0, 0.015 9.7-10.0,
                             # 0.02 7.8-8.0, 0.025 8.7, 0.03 6.5-7.9, 0.035 3.2 good steps in a row
  # λ, Eq. 11b (not given by the paper). In double support the back leg's hip and knee get
  # 0.3: the paper's Table 2 has the back hip and knee doing half of the push-off's positive
  # work (17 + 17 of 71 J), which at λ = 1 never pays against the CoM-speed objective. The
  # stance hip's 0.25 in the swing phase and the front hip's 0.2 in double support: as
  # configs/basic_gait.yaml (sessions 18 and 24).
  move_suppression: {hip: 1, knee: 1, ankle: 1, stance_hip: 0.25, push_off_hip: 0.3, push_off_front_hip: 0.2, push_off_knee: 0.3, push_off_ankle: 0.2}
  torque_limit: 250          # N m: a physiological bound, not the 60 N m experiment of 3.2.1
  # App. B re-run from the current CoM state at every swing sample: the swing's end follows
  # the body instead of a clock set at toe-off (the femur reference, from S, is unchanged)
  replan_swing: true
  # A fall is the body's (DESIGN.md: a non-foot point at the ground, the hip too low, the
  # trunk past its limit), not App. B's: where its pendulum cannot carry the CoM to the heel
  # contact from a swing start, the swing goes on with the previous swing's planned T and
  # the re-plan above (not in the paper, which does not say; README "Walking", session 11)
  swing_without_reachable_contact: true
  push_off_min_horizon: 2    # samples: double support ends by the clock, its end point is held 2 ahead
  stance_force_limits: false            # as configs/basic_gait.yaml (session 4)
  relax_stance_ankle_at_toe_off: true   # as configs/basic_gait.yaml
initial_state:
  posture: walking           # start just after toe-off, moving forward (Sect. 3.1 "from
  walking:                   # initial conditions, a symmetric cyclic gait ... within one step")
    stance_leg: right
    speed: 1.25               # m/s: session 4's walking start (the basic gait's until session 9)
    stance_leg_angle: 15      # deg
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
  # defaults; the first at the weight of Table C2's push-off objectives, the second at γ 1000
  # since session 15, as in configs/basic_gait.yaml): the back knee flexed
  # at the end of double support (human toe-off ≈ 40°), without which the swing starts with
  # the toe on the ground; and the swing ankle at App. B's posture (0°) at heel contact,
  # without which the controller holds it dorsiflexed and the foot lands at 45° and slaps
  # down. A third, the stance foot kept flat in the swing phase (sessions 2-3: without it the
  # stance ankle became a lever for the swing objectives), is off since session 4: with the
  # stance ankle restarted from zero at toe-off it only shortens the walks (49 starts: 9.7-10.0
  # good steps with it at γ 100, 12.3-13.1 without).
  back_knee_flexion_at_toe_off: 35   # deg
  back_knee_weight: 100              # γ per rad
  stance_foot_flat_weight: 0         # γ per rad: off since session 4 (README "Walking")
  swing_ankle_weight: 1000           # γ per rad (reference: swing_ankle_at_contact, 0°; session 15)
  front_foot_flat_weight: 50         # γ per rad: the front foot lowered to flat in double support,
  front_foot_flat_time: 0.1          # s: as configs/basic_gait.yaml (session 25)
  push_off:                          # as configs/basic_gait.yaml: Table C2 + the radial velocity + the back thigh rate
    objectives:
      - {output: com_velocity_x, reference: reconstructed, weight: 100, type: end_point}
      - {output: front_knee_flexion, reference: 20, weight: 100, type: end_point}
      - {output: trunk_angle, reference: trunk, weight: 200, type: continuous}
      - {output: front_com_radial_velocity, reference: 0, weight: 100, type: continuous}
      - {output: back_thigh_rate, reference: 172, weight: 5, type: end_point}
