# biped simulate configs/passive_drop.yaml
#
# A passive drop: the biped in its neutral standing posture (every joint at its neutral
# angle, both feet flat) is released with its soles 3 cm above level ground, with no active
# joint torques at all. It lands flat on heels and balls (≈ 78 ms), and the passive joint
# structures of Table C1 (K hip 5, knee 35, ankle 58 N m/rad: weak next to body weight times
# any lever arm) cannot hold it up: the knees buckle, the trunk tips backward about the hips,
# the heels lift, and by 1.5 s the knees have folded into their flexion stops (−140°).
#
# The perturbation: the knees start flexing at 20°/s (thighs +10°/s, shanks −10°/s, q̇
# below). Without it nothing would happen: the symmetric upright posture is an (unstable)
# equilibrium, the straight knees rest on their extension stops, and a vertical landing does
# not disturb it.
#
# Only the feet touch the floor in this model (trunk and knees would pass through it), so
# the collapse exercises the plant (contact, passive joints, stops, mode switches); it is
# not a picture of a real fall.
#
# Every key not given here keeps its default (configs/defaults.yaml lists them all).
# Try: biped simulate configs/passive_drop.yaml --set initial_state.drop_height=0.10

initial_state:
  posture: standing        # upright, joints at neutral, feet flat
  drop_height: 0.03        # m: soles 3 cm above the floor at t = 0
  # q̇: [hip x, hip y (m/s), φ trunk, thigh r, shank r, foot r, thigh l, shank l, foot l (deg/s)]
  qdot: [0, 0, 0, 10, -10, 0, 10, -10, 0]

simulation:
  duration: 1.5            # s of simulated time
  record_rate: 500         # Hz: a sample every 2 ms in /runs/0

controller:
  type: none               # passive: no active joint torques
