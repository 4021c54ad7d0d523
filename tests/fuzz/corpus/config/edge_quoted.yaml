body: {mass: "70", height: '1.8'}
physics: {joint_damping: 'true'}
