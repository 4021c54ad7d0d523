{mass: 60, segments: {thigh: {mass: 8}}, foot: {heel: [-0.05, -0.07]}}
