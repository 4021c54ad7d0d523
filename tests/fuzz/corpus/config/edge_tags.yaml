body: !!map {mass: !!float 70, height: !custom 1.8}
physics: {joint_stops: !!bool true}
