#set body.mass=70
#set joints.all_knees={damping: 2, stance: {stiffness: 9}}
#set gait.step_time=~
body:
  height: 1.8
