# The paper's basic gait (Sect. 3.1): S 0.75 m, V_TO 1.25 m/s, double support 0.17 s; the
# step time T is reconstructed from them at the start of every swing (App. B). Objectives:
# Table C2 (the defaults of gait/gait_spec.cpp). Everything not listed keeps the defaults of
# configs/defaults.yaml (80 kg, 1.90 m, Table C1 joints, App. C contact, level ground).
#
#   build/biped simulate configs/basic_gait.yaml --json
#
# Status (see README "Walking"): from this start the controller walks all 10 cycles, as it
# does from all 169 starts (also with session 25's front foot lowered to flat; 157 before session 24, 139 before session 23, 121 before session 18; 1.1-1.4 m/s x 12-18 deg,
# scripts/walk_robustness.py; the closed loop is chaotic, so one walk is one sample). The start is session 4's walking start
# (1.25 m/s x 15 deg, which the experiments keep) moved to 1.275 m/s in session 9: with the
# thigh-rate objective 1.25 m/s walks in one of two rounding-level variants and falls after 7
# steps in the other, and 1.275 is its nearest neighbour on the 169-start grid that walks in
# both (so do all eight neighbours of 1.25 x 15). The paper does not give its initial state.
# Passive joint structures (README "Human passive joint moments", session 23): Riener &
# Edrich's (1999) passive moments from human data at every joint, added to Table C1's springs,
# as the paper adds its own human-data structures (Yoon & Mansour 1982, Mansour & Audu 1986,
# whose coefficients we do not have). Over 169 starts 157 walk (none: 139), in both
# rounding-level variants (156 against 134), with no flights and half the stride change.
physics:
  riener_edrich: all
controller:
  type: qdmc
  sample_time: 0.015         # s (not given by the paper): README "Walking", 49 starts: 0.01 4.0, 0.015 9.7-10.0,
                             # 0.02 7.8-8.0, 0.025 8.7, 0.03 6.5-7.9, 0.035 3.2 good steps in a row;
                             # session 20, 169 starts on this gait: 0.01 8, 0.0125 93, 0.015 139 (134 in
                             # the rounding variant), 0.0165 129, 0.0175 120 (125), 0.0185 113, 0.02 115
                             # walk 10 cycles (README "Where the falls happen")
  # λ, Eq. 11b (not given by the paper). In double support the back leg's hip and knee get
  # 0.3: the paper's Table 2 has the back hip and knee doing half of the push-off's positive
  # work (17 + 17 of 71 J), which at λ = 1 never pays against the CoM-speed objective.
  # Session 18: the stance hip 0.25 in the swing phase. It is the joint that holds the trunk
  # up on the stance leg; at λ 1 the trunk's objective pushed with the swing hip instead, and
  # the femur that push threw forward was braked by every joint, the stance ankle included
  # (README "Which objective asks for a torque"). Of 1, 0.5, 0.3, 0.25, 0.2, 0.15 and 0.1
  # over the 169 starts, 0.25 and 0.2 walk the most (139 each; 134 and 135 in the rounding-
  # level variant, against 121 and 121 at 1; 0.15 112, 0.1 40); 0.25 lies further from the
  # fall-off below 0.2, with a smaller stride-to-stride change (README "The stance hip's
  # λ"). The swing hip then does half its work, nearer the paper's nearly passive swing.
  # Session 24: the front hip 0.2 in double support (the back hip stays at 0.3), by the same
  # reason: the front leg is the one that takes the body and bears it through the next
  # swing, so its hip should hold the trunk, not the back hip that is to swing the leaving
  # thigh forward. Of 0.3 (as the back hip; until session 24), 0.25, 0.2, 0.15, 0.125, 0.1
  # and 0.05 over the 169 starts, 0.2 walks the most (169 of 169; 167 in the rounding-level
  # variant, against 157 and 156 at 0.3; 0.25 160, 0.15 167, 0.125 167, 0.1 160, 0.05 85; below
  # 0.15 T shortens, to 0.42 s at 0.05, with more flights); on session 18's gait, without the
  # human passive moments, it walked fewer (134 against 139; README "The front hip holds the
  # trunk in double support").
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
  # Not in the paper (README "Walking", session 4): Eq. 16's limits on the stance feet's
  # normal forces off (late in a swing the free response rolls the stance foot onto its ball,
  # as a human heel rises, and the limits then make the QP tip the foot in one sample), and
  # the stance ankle's torque restarted from zero at toe-off (App. B's pendulum about the
  # stance ankle has no ankle moment; held from the push-off, no objective removes it and its
  # CoP ahead of the ankle brakes the body all swing).
  stance_force_limits: false
  relax_stance_ankle_at_toe_off: true
initial_state:
  posture: walking           # start just after toe-off, moving forward (Sect. 3.1 "from
  walking:                   # initial conditions, a symmetric cyclic gait ... within one step")
    stance_leg: right
    speed: 1.275              # m/s (see the status above; 1.25 until session 9)
    stance_leg_angle: 15      # deg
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
  # Two objectives NOT in Table C2 (README "Walking"; 0 switches them off, as in the code's
  # defaults): the back knee flexed at the end of double support (human toe-off ≈ 40°), at the
  # weight of Table C2's push-off objectives, without which the swing starts with the toe on
  # the ground; and the swing ankle at App. B's posture (0°) at heel contact, without which
  # the controller holds it dorsiflexed and the foot lands at 45° and slaps down. The ankle's
  # weight is γ 1000 since session 15 (100 before), between Table C2's swing end points (knee
  # 200, femur 2000; with this ankle they set where App. B puts the heel): of 100, 300, 1000
  # and 3000 over the 169 starts, 1000 walks the most, in both rounding-level variants (121
  # and 121 against 104 and 104), with the fewest flights and the least stride-to-stride
  # change. The ankle still lands about 11° dorsiflexed, at 100, 1000 or 10000: the free
  # response lands the foot before the horizon ends and the floor turns it flat, so the QP
  # dorsiflexes the foot in the air against that (README "How steady, over the starts").
  # A third, the stance foot kept flat in the swing phase (sessions 2-3: without it the
  # stance ankle became a lever for the swing objectives), is off since session 4: with the
  # stance ankle restarted from zero at toe-off it only shortens the walks (49 starts: 9.7-10.0
  # good steps with it at γ 100, 12.3-13.1 without).
  back_knee_flexion_at_toe_off: 35   # deg
  back_knee_weight: 100              # γ per rad
  stance_foot_flat_weight: 0         # γ per rad: off since session 4 (README "Walking")
  swing_ankle_weight: 1000           # γ per rad (reference: swing_ankle_at_contact, 0°)
  # Session 25 (README "The front foot lowered to flat"), not in Table C2: the front foot
  # lowered in double support from its heel-contact angle to flat along a straight reference
  # that reaches flat 0.1 s after heel contact (human foot flat at ~0.1 s, by eccentric
  # tibialis anterior work), a continuous objective. Without it the ball slaps down at -213
  # deg/s (1.8 kN), in 7 of 19 double supports it lifts off again, and those swings start
  # with the stance foot on its heel: the step-to-step scatter of T (sd 0.034 s). With it the
  # ball lands at -122 deg/s (0.9 kN) and stays, T's sd is 0.004 s, and the stride map has
  # all multipliers inside the unit circle at three of six toe-offs (none before). Of γ 30,
  # 40, 50, 75, 100 and 200 over the 169 starts (167, 168, 169, 163, 115, 0 walk), 50 walks
  # the most, in both rounding-level variants (169 and 169, against 169 and 167 without it),
  # with no flights; T is unchanged (0.546 s), E_m 5.5 % lower.
  front_foot_flat_weight: 50         # γ per rad
  front_foot_flat_time: 0.1          # s after heel contact
  # Table C2's push-off objectives and two more, not in the paper: (1) the CoM's velocity along
  # the front leg (from its ankle) held at 0 through double support, at the weight of Table
  # C2's push-off objectives. App. B plans the swing as the CoM on a circle about that ankle;
  # without it the push-off launches the body along the leg (flights of 0.15-0.24 s seen).
  # Session 21: it is also what keeps the double support's load on the back leg (it builds the
  # back ankle's push), where the paper's front leg takes the weight and its knee yields; as a
  # limit instead (<= 0 over the second half) 55 of the 169 starts walk (README "Who carries
  # the double support").
  # (2) Session 9: the back thigh's rate at the end of double support, 172 deg/s (3 rad/s, the
  # walking start's swing_thigh_rate), at a low weight, γ 5 per rad/s: of 0-1000 tried, the
  # one with the most of 169 starts walking 10 cycles, in two rounding-level variants (104 and
  # 104, against 96 and 97 without it, 94 and 91 at γ 10, 37-53 at 30 and more; README "The
  # back thigh's rate at the end of double support"). The swing hip then pushes less early in
  # the swing (peak +61 against +76 N m) and the stance ankle brakes less (-40 against -47 N m):
  # T 0.542 against 0.579 s, speed 1.003 against 0.946 m/s, E_m 2.26 against 2.79 (169-start
  # means).
  push_off:
    objectives:
      - {output: com_velocity_x, reference: reconstructed, weight: 100, type: end_point}
      - {output: front_knee_flexion, reference: 20, weight: 100, type: end_point}
      - {output: trunk_angle, reference: trunk, weight: 200, type: continuous}
      - {output: front_com_radial_velocity, reference: 0, weight: 100, type: continuous}
      - {output: back_thigh_rate, reference: 172, weight: 5, type: end_point}
