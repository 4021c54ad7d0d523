# biped simulate configs/quiet_standing.yaml
#
# Quiet standing with the joints held stiff: every joint's passive spring is made very stiff
# (K 20000 N m/rad, D 500 N m s/rad) about the neutral standing posture, so the body is
# nearly one rigid body. Released 5 mm above level ground, it lands on both feet, the contact
# springs ring down (time constant D_gy/K_gy = 10 ms) and it settles standing: the vertical
# ground reaction forces then carry the body weight (80 kg × 9.81 m/s² = 784.8 N), shared
# between heels and balls by the lever rule about the centre of mass.
#
# Every key not given here keeps its default (configs/defaults.yaml lists them all).

joints:
  all_hips:   {stiffness: 20000, damping: 500}   # N m/rad, N m s/rad; neutral 0°
  all_knees:  {stiffness: 20000, damping: 500}
  all_ankles: {stiffness: 20000, damping: 500}

initial_state:
  posture: standing
  drop_height: 0.005       # m: soles 5 mm above the floor at t = 0

simulation:
  duration: 1.5            # s: the contact transient is over well within 0.5 s
  record_rate: 200         # Hz

controller:
  type: none               # no active torques: the stiff springs hold the posture
