# biped: every config key with its default value.
#
# Loading this file gives exactly the built-in defaults (test ConfigDefaults.FileEqualsBuiltIn).
# Copy it and change what you need; a key you leave out keeps the default below. Loading is
# strict: an unknown key, a duplicated key, a wrong type or an out-of-range value is an error
# naming file:line:column and the key. Any key can be overridden on the command line:
#   biped model my.yaml --set body.mass=70 --set joints.all_knees.stiffness=50
#
# Units: SI, except angles, which are in DEGREES here (radians inside the program).
# Joint angles θ = φ_distal − φ_proximal (src/model/types.hpp): hip θ > 0 is flexion,
# knee θ < 0 is flexion, ankle θ > 0 is dorsiflexion.
# `biped model CONFIG` prints the resulting body.

# ---- body (Sect. 2.1) -------------------------------------------------------------------
# Deviation from the paper: the paper scales the segments to an 80 kg, 1.90 m male with
# Chandler et al. (1975); we use Winter's table of Dempster's proportions (Winter,
# Biomechanics and Motor Control of Human Movement, Table 4.1), scaled by mass M and height H
# (src/model/body.hpp). Segment and foot values given below in `segments` and `foot` then
# replace the scaled ones, whatever their order in the file.
body:
  mass: 80      # kg, > 0 and ≤ 500: body mass M the segments are scaled from (paper: 80)
  height: 1.9   # m, > 0 and ≤ 3: body height H the segments are scaled from (paper: 1.90)
  # Segment overrides, applied after scaling. Default: the scaled values, shown here for
  # 80 kg and 1.90 m (commented out: a copy of this file then still rescales with body.mass
  # and body.height). thigh, shank and foot apply to both legs. Keys per segment:
  #   mass (kg, > 0), length (m, > 0: proximal to distal joint; trunk: hip to shoulder; foot:
  #   ankle to ball), com: [x, y] (m: centre of mass in the segment frame, origin at the
  #   proximal joint, x forward, y up at φ = 0), inertia (kg m², > 0: about the CoM).
  segments:
    # trunk:                  # head-arms-trunk (HAT)
    #   mass: 54.24           # 0.678 M
    #   length: 0.5472        # 0.288 H
    #   com: [0, 0.34255]     # 0.626 × length above the hip
    #   inertia: 3.99554      # mass × (0.496 × length)²
    # thigh:
    #   mass: 8               # 0.100 M
    #   length: 0.4655        # 0.245 H
    #   com: [0, -0.20156]    # 0.433 × length below the hip
    #   inertia: 0.18086      # mass × (0.323 × length)²
    # shank:
    #   mass: 3.72            # 0.0465 M
    #   length: 0.4674        # 0.246 H
    #   com: [0, -0.20238]    # 0.433 × length below the knee
    #   inertia: 0.07412      # mass × (0.302 × length)²
    # foot:
    #   mass: 1.16            # 0.0145 M
    #   length: 0.1808        # |ankle → ball|
    #   com: [0.08094, -0.03705]   # 0.0426 H ahead of, 0.0195 H below the ankle
    #   inertia: 0.00856      # mass × (0.475 × |ankle → ball|)²
  # Foot contact geometry, both feet: [x, y] relative to the ankle, foot frame (m, each in
  # [-1, 1]). Default: scaled from H (gait2d / Winter); commented out for the same reason.
  foot:
    # heel: [-0.06308, -0.0741]   # heel contact point: 0.0332 H behind, 0.039 H below the ankle
    # ball: [0.16492, -0.0741]    # ball (metatarsal head) contact point: 0.0868 H ahead
    # toe: [0.22496, -0.0741]     # toe tip, drawing only: 0.1184 H ahead
  # head_top_above_hip: 0.893     # m, > 0: top of the head above the hip (0.470 H; drawing
  #                               # and the standing height only)

# ---- joints (Sect. 2.1; App. C, Table C1; src/model/joints.hpp) ------------------------------
# Per joint: a linear spring and damper about the neutral angle (Table C1), smooth (C1)
# range-of-motion stops, and whether the controller may drive it. Deviation from the paper:
# its nonlinear stops (Yoon & Mansour 1982; Mansour & Audu 1986) are replaced by soft stops
# (REFERENCE.md §3).
#
# Order of application: the both-sides sections all_hips, all_knees, all_ankles first, then
# the per-side sections below on top of them, whatever their order in the file. They take
# the same keys as a joint, e.g.:
#   all_hips: {damping: 5}
#   all_knees: {stiffness: 50, stance: {stiffness: 1000}}
#   all_ankles: {actuated: false}
#
# `stance` (optional): a second spring/damper used while this leg is the stance leg
# (Sect. 3.2.3, the knee "locked in stance"); keys not given in it keep the joint's own;
# ~ means none. Example: stance: {stiffness: 1000}
joints:
  right_hip:
    actuated: true           # bool: false makes it a passive joint (no active torque)
    stiffness: 5             # N m/rad, ≥ 0: spring K (Table C1)
    damping: 4               # N m s/rad, ≥ 0: damper D (Table C1)
    neutral: 0               # deg, in [-180, 180]: spring rest angle θ₀
    range: [-30, 120]        # deg, [min, max], min < max: range of motion (flexion +)
    stop_stiffness: 5000     # N m/rad, ≥ 0: stiffness of the stops (gait2dc)
    stop_smoothing: 2        # deg, in (0, 45]: stop corner width δ
    stop_damping: 0          # N m s/rad, ≥ 0: not in the paper: damping inside a stop (0: elastic)
    stance: ~                # map {stiffness, damping} or ~ (none)
  right_knee:
    actuated: true
    stiffness: 35            # Table C1
    damping: 3               # Table C1
    neutral: 0
    range: [-140, 0]         # flexion −, no hyperextension
    stop_stiffness: 5000
    stop_smoothing: 2
    stop_damping: 0
    stance: ~
  right_ankle:
    actuated: true
    stiffness: 58            # Table C1
    damping: 1.32            # Table C1
    neutral: 0
    range: [-35, 30]         # dorsiflexion +
    stop_stiffness: 5000
    stop_smoothing: 2
    stop_damping: 0
    stance: ~
  left_hip:
    actuated: true
    stiffness: 5
    damping: 4
    neutral: 0
    range: [-30, 120]
    stop_stiffness: 5000
    stop_smoothing: 2
    stop_damping: 0
    stance: ~
  left_knee:
    actuated: true
    stiffness: 35
    damping: 3
    neutral: 0
    range: [-140, 0]
    stop_stiffness: 5000
    stop_smoothing: 2
    stop_damping: 0
    stance: ~
  left_ankle:
    actuated: true
    stiffness: 58
    damping: 1.32
    neutral: 0
    range: [-35, 30]
    stop_stiffness: 5000
    stop_smoothing: 2
    stop_damping: 0
    stance: ~

# ---- foot-floor contact (App. A; constants from App. C; src/model/contact.hpp) --------------
contact:
  stiffness_x: 100000        # N/m, ≥ 0: tangential (stick) spring K_gx
  stiffness_y: 1000000       # N/m, ≥ 0: normal spring K_gy
  damping_x: 1000            # N s/m, ≥ 0: tangential damper D_gx
  damping_y: 10000           # N s/m, ≥ 0: normal damper D_gy
  friction: 0.5              # μ, ≥ 0: Coulomb friction coefficient
  normal_damper_pulls: false # bool: true, Eq. A1 unclamped (the damper pulls a penetrating
                             # point that moves up; friction on |F_n|); false, F_n ≥ 0
  enabled: true              # bool: false, no ground contact at all (tests, free fall)

# ---- ground --------------------------------------------------------------------------------
ground:
  slope: 0                   # r, dimensionless, in [-1, 1]: ground y = r x (0.1 is 5.7° uphill)

# ---- physics -------------------------------------------------------------------------------
physics:
  gravity: 9.81              # m/s², in [0, 100]: gravitational acceleration, along −y
  joint_damping: true        # bool: false, no passive joint damping (energy tests)
  joint_stops: true          # bool: false, no range-of-motion stops (tests)
  riener_edrich: none        # none, hips_knees, ankles or all: Riener & Edrich's (1999) human passive moments added to Table C1's

# ---- integrator (SUNDIALS CVODE, BDF, dense direct solver; src/plant/settings.hpp) ----------
integrator:
  relative_tolerance: 1.0e-06   # in (0, 0.1]
  absolute_tolerance: 1.0e-08   # in (0, 1]: on q (m, rad) and q̇ (m/s, rad/s)
  max_step: 0                   # s, ≥ 0: largest internal step; 0 is no limit
  max_steps_per_call: 20000     # integer ≥ 1: CVODE mxstep per advance()
  max_events_per_call: 200      # integer ≥ 1: contact mode switches per advance() (chattering)
  # How CVODE works; each changes results only within the tolerances (README "Speed"):
  jacobian: analytic            # analytic (AD, plant/linearize.hpp) | difference_quotient
                                # (CVODE's own, 18 RHS each): the Newton iteration's Jacobian
  continuation: true            # bool: an advance() that starts where the last one ended (same
                                # state, modes, input) continues CVODE instead of restarting it
  linear_solver: schur          # schur (a 9 × 9 LU of the Newton matrix's Schur complement,
                                # plant/newton_schur.hpp) | eigen_lu (Eigen's 18 × 18
                                # PartialPivLU) | sundials_dense (SUNLinSol_Dense): the same
                                # systems, solved to rounding
  vector_ops: fixed_length      # fixed_length | serial: CVODE's vector arithmetic at compile-time
                                # length 18 or SUNDIALS' serial N_Vector; the same bits

# ---- simulation ----------------------------------------------------------------------------
simulation:
  duration: 1                # s, > 0: simulated time
  record_rate: 500           # Hz, in (0, 1e6]: trajectory samples stored per second

# ---- initial state (coordinates: src/model/types.hpp) -----------------------------------------
initial_state:
  posture: standing          # one of: standing (upright, joints at neutral, feet flat),
                             # walking (the start of a swing phase, moving forward; see walking),
                             # recorded (a recorded walk's state at a toe-off; see recorded)
  drop_height: 0             # m, in [0, 2]: soles this high above the floor at the start
  # q: [hip x, hip y, φ trunk, φ thigh r, φ shank r, φ foot r, φ thigh l, φ shank l, φ foot l]
  # (m, m, then absolute segment angles from the vertical in deg); replaces the posture.
  q: ~                       # list of 9, or ~ (use the posture)
  qdot: [0, 0, 0, 0, 0, 0, 0, 0, 0]   # m/s, m/s, then deg/s × 7; same order as q
  walking:                   # posture: walking — just after toe-off (gait/initial_posture.hpp)
    stance_leg: right        # right | left: the foot on the ground at t = 0
    speed: 1.25              # m/s: hip horizontal velocity
    stance_leg_angle: 15     # deg: straight stance leg from the vertical, ankle ahead of hip +
    swing_thigh_angle: -15   # deg: the swing thigh behind the hip
    swing_knee_flexion: 40   # deg: knee flexed at toe-off (human ~40°)
    swing_foot_angle: -30    # deg: toe down
    swing_thigh_rate: 3      # rad/s: the swing thigh already moving forward
    swing_knee_flexion_rate: 3   # rad/s: the knee still flexing
    trunk_angle: 0           # deg, forward lean +
    penetration: 0.0002      # m: stance sole in the ground (about the static load)
  recorded:                  # posture: recorded — where a recorded walk was, at one of its toe-offs
    file: ""                 # a walk's HDF5 (biped simulate -o, or a sweep's with store_trajectories), from the working directory
    toe_off: 1               # which toe-off (1: its first swing, t = 0); q, q̇, contacts, u(k−1) restored (store/walk_start.hpp)
    run: 0                   # which run of the file, /runs/<run> (a sweep with store_trajectories: its point)
    dq: [0, 0, 0, 0, 0, 0, 0, 0, 0]      # not in the paper: added to the recorded q (m, m, deg × 7;
                             # order of q above), the contact anchors left where they were: a
                             # perturbation, for the stride map (scripts/stride_map.py)
    dqdot: [0, 0, 0, 0, 0, 0, 0, 0, 0]   # the same for q̇ (m/s, m/s, deg/s × 7)
    du: [0, 0, 0, 0, 0, 0]   # N m: the same for the torques u(k−1) held into the first sample
                             # (right hip, knee, ankle, left hip, knee, ankle)

# ---- controller (Sect. 2.3) ----------------------------------------------------------------
controller:
  type: none                 # one of: none (no active torques: passive dynamics),
                             # qdmc (the QDMC global controller walking the gait)
  sample_time: 0.03          # s: QDMC sample Δt (not given by the paper; gait_spec.hpp)
  move_suppression:          # λ of Eq. 11b, cost per N m of torque move (not given by the paper;
    hip: 1                   # see src/gait/gait_spec.hpp and the README for the reasoning)
    knee: 1
    ankle: 1                 # in the swing phase
    push_off_hip: 1          # in double support (push-off) ...
    push_off_knee: 1
    push_off_ankle: 0.2      # ... the push-off must be able to use the ankles
    stance_hip: ~            # not in the paper: the stance leg's λ in the swing phase; ~: as
    stance_knee: ~           # hip/knee/ankle above (both legs alike)
    stance_ankle: ~
    push_off_front_hip: ~    # the front leg's λ in double support; ~: as push_off_hip ...
    push_off_front_knee: ~
    push_off_front_ankle: ~  # (at 0.2 the front ankle is a free lever that slaps the foot down)
  torque_weight:             # not in the paper: ρ on the torques themselves, ρ² Σ u² over the
    hip: 0                   # horizon (per N m and sample; 0: none, Eq. 19 as the paper's). In
    knee: 0                  # the swing phase ...
    ankle: 0
    push_off_hip: 0          # ... in double support ...
    push_off_knee: 0
    push_off_ankle: 0
    stance_hip: ~            # ... and the stance leg's own in the swing phase; ~: as above
    stance_knee: ~
    stance_ankle: ~
  min_horizon: 3             # samples: the end point is held this far ahead at the phase end
  push_off_min_horizon: 0    # samples, in double support (its end is a clock); 0: min_horizon
  torque_limit: 250          # N m: |u| bound on every active torque (Eq. 15); 10000 = none
  move_limit: 10000          # N m per sample: |Δu| bound (Eq. 18); 10000 = none
  move_blocks: 0             # 0: one move per sample (the paper); n: blocks 1,1,2,2,4,4,...
  stance_force_limits: true  # stance feet's normal forces ≥ min_normal_force (Eq. 16)
  min_normal_force: 0        # N
  push_off_force_limits: true    # the force limits also in double support
  back_heel_force_limit: false   # in double support also limit the back heel
  back_ball_force_limit: true    # in double support limit the back ball (it lifts at toe-off)
  push_off_on_ball: true     # double support: linearize with the back heel off the ground
  push_off_front_ball_pinned: false  # double support: linearize with the front ball pinned where it
                             # is until it lands (the foot as if flat; session 22: 0 of 169 walk)
  relax_swing_leg_at_toe_off: true   # the swing leg's torques restart from zero at toe-off
  relax_stance_ankle_at_toe_off: false  # not in the paper: the stance ankle's too (App. B's
                             # pendulum has no ankle moment); false: it holds the push-off's
  step_response: linearized  # swing phase: linearized (the paper: S_i from the linearization at
                             # x(k)) or nonlinear (runs with each input stepped by step_response_delta)
  push_off_step_response: linearized   # the same in double support
  step_response_delta: 10    # N m
  linearization: every_sample   # swing phase: every_sample (Sect. 2.3: "at the new working
                             # point, this procedure is repeated") or phase_start (Fig. 3 read
                             # literally: linearize once, keep the step responses for the phase)
  push_off_linearization: every_sample   # the same in double support
  iterations: 1              # QPs per sample: 1 the paper's; n > 1 refines the plan against the
                             # nonlinear model (Gauss-Newton; control/successive_qdmc.hpp)
  free_response_refresh: 1   # not in the paper: 1 integrates y* at every sample; n > 1: up to
                             # n - 1 samples in a row shift the last prediction (README "Performance")
  output_jacobian_along_free_response: false   # not in the paper: S_i = C(x*_i) W_i, the
                             # output Jacobian at the free response's i-th state (false: at x(k))
  free_response_along_last_plan: false   # not in the paper: y* is the nonlinear run along the
                             # inputs the previous sample planned, less the linear model's
                             # response to them, in the swing phase (false: inputs held, the paper's)
  push_off_free_response_along_last_plan: false   # the same in double support
  drop_limits_when_infeasible: false   # a QP the output limits make infeasible is solved again
                             # without them (false: the paper's scheme, inputs held)
  qp_square_root_condition: ~   # not in the paper: a QP whose Hessian's condition (estimated,
                             # /runs/0/samples/qp_condition) exceeds this, or whose Cholesky fails, is
                             # solved again from the QR factor of [ΓA; Λ] (README "Walking": 1e10
                             # removes the stride map's floor); ~: never (the normal equations only)
  swing_foot_predicted_in_air: false   # not in the paper: the swing phase's free response lets the
                             # swing foot pass through the ground, as its linearization (foot in
                             # the air) does (false: it lands, as in the plant)
  swing_prediction_ends_at_touch_down: false  # not in the paper: the swing phase's prediction
                             # stops at the swing foot's first touch-down and holds its outputs
                             # there (the end points are for the heel contact; false: it goes on
                             # past the landing, the floor turning the foot flat)
  replan_swing: false        # re-run App. B at every swing sample (the swing's end follows the body)
  swing_time_offset: 0       # s, in [-0.5, 0.5]: a diagnostic, added to App. B's step time wherever it sets the swing's horizon
  swing_without_reachable_contact: false   # not in the paper: swing on the previous plan when App. B cannot reach the heel contact (false: fell)
  swing_ends_at_rest: true   # the swing ends when a swing-foot point comes to rest in front of the
                             # stance foot (Sect. 2.1: "reaches zero velocity"); false: at its first
                             # touch-down there (a sliding brush then ends the step)
  double_support_ends_at_toe_off: false  # true: double support ends when the back toe leaves the
                             # ground (Sect. 2.1), at the latest at twice its planned duration;
                             # false: also when its planned duration is over
  samples_start_at_heel_contact: false  # true: the sample in which the swing ends is cut at the
                             # heel contact and the double support's samples start there; false: a
                             # fixed grid of sample times (the push-off starts at the next one)
  clearance:                 # swing-foot clearance limit (not in Table C2)
    height: 0.01             # m: heel and ball at least this high ...
    start_fraction: 0.15     # ... from this fraction of the planned swing ...
    active_fraction: 0.6     # ... to this fraction
    until_shank_vertical: false  # not in the paper: the window lasts at least until the swing shank
                             # passes the vertical (the foot's lowest point; at its present rate)
    ground: ~                # m: not in the paper: after that window, to the horizon's last sample but
                             # one, heel and ball at least this high (~0: the plan may not put the
                             # foot through the ground); ~: off
  prediction:                # the free response y*'s integrator (as integrator above)
    relative_tolerance: 1.0e-06
    absolute_tolerance: 1.0e-08
    max_step: 0
    max_steps_per_call: 20000
    max_events_per_call: 200
    jacobian: analytic
    continuation: true
    linear_solver: schur
    vector_ops: fixed_length

# ---- gait (Sect. 2.2, App. B) --------------------------------------------------------------
# Exactly two of step_length (S), step_time (T), push_off_speed (V_TO) for each leg; the third
# is reconstructed at the start of every phase. Keys here apply to both legs; right/left
# override them for one leg (asymmetric gaits).
gait:
  step_length: ~             # m
  step_time: ~               # s
  push_off_speed: ~          # m/s
  right:                     # the right leg's step (S, T) and push-off (V_TO)
    step_length: 0.75
    step_time: ~
    push_off_speed: 1.25
  left:
    step_length: 0.75
    step_time: ~
    push_off_speed: 1.25
  double_support_time: 0.17  # s (paper: 0.17)
  trunk_angle: 0             # deg, forward lean +
  cycles: 10                 # strides to walk
  swing_knee_flexion_at_contact: 4   # deg: App. B posture at heel contact (Table C2)
  swing_ankle_at_contact: 0  # deg, dorsiflexion +
  back_knee_flexion_at_toe_off: 0    # deg; not in Table C2: back knee at the end of double support (0: off)
  back_knee_weight: 100              # γ per rad of that objective
  stance_foot_flat_weight: 0         # γ per rad; not in Table C2: stance foot flat in swing (0: off)
  swing_ankle_weight: 0              # γ per rad; not in Table C2: swing ankle at heel contact (0: off)
  front_foot_flat_weight: 0          # γ per rad; not in Table C2: front foot lowered to flat in double support (0: off)
  front_foot_flat_time: 0.1          # s after heel contact: that reference reaches flat (human foot flat ~0.1 s)
  front_foot_flat_after_ball_contact: false  # true: that objective from the front ball's touch-down, flat, no ramp
  # Table C2: the objectives of each phase. output: a name from gait/outputs.hpp (trunk_angle,
  # com_velocity_x, <leg>_<what> with leg swing/stance/front/back/right/left); reference: in
  # the output's unit (deg for angles, m/s, N, m), or `reconstructed` (App. B: the swing femur
  # and the CoM speed) or `trunk` (gait.trunk_angle); weight: γ per SI unit (rad, m/s);
  # type: end_point (at the phase's end) or continuous. A list given replaces the whole list.
  # limits: output limits over the horizon (Eq. 16): {output, min, max, from, to} with min/max
  # in the output's unit (~ for none) and from/to fractions of the phase.
  swing:
    objectives:
      - {output: swing_knee_flexion, reference: 4, weight: 200, type: end_point}
      - {output: swing_thigh_angle, reference: reconstructed, weight: 2000, type: end_point}
      - {output: stance_knee_flexion, reference: 0, weight: 60, type: continuous}
      - {output: trunk_angle, reference: trunk, weight: 200, type: continuous}
    limits: []     # e.g. [{output: swing_heel_height, min: 0.01, max: ~, from: 0.15, to: 0.6}]
  push_off:
    objectives:
      - {output: com_velocity_x, reference: reconstructed, weight: 100, type: end_point}
      - {output: front_knee_flexion, reference: 20, weight: 100, type: end_point}
      - {output: trunk_angle, reference: trunk, weight: 200, type: continuous}
    limits: []
