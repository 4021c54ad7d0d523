# a YAML syntax error: the list is never closed
body:
  mass: 70
  foot:
    heel: [-0.06, -0.07
