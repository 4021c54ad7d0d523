body: {mass: 4.9e-324, height: 1e-300}
simulation: {duration: 1.7976931348623157e308, record_rate: 1e6}
initial_state: {q: [0, 1.2, 1e308, -1e308, 0.1, 1e-320, 0, 0, 0], qdot: [0,0,0,0,0,0,0,0,1e308]}
