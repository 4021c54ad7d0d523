body.mass=70
gait={cycles: 3}
