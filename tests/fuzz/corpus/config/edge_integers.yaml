integrator: {max_steps_per_call: 2147483647, max_events_per_call: 99999999999}
gait: {cycles: +1000, right: {step_length: .5, step_time: 0.4, push_off_speed: ~}}
controller: {min_horizon: -0, move_blocks: 00040}
