# not one of the choices
initial_state:
  posture: lying
