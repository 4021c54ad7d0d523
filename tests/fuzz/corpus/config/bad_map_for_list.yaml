# a map where a list is expected
body:
  foot:
    heel: {x: -0.06, y: -0.07}
