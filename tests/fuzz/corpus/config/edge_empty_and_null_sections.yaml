joints:
  left_knee:
    stance: ~
    range: [5, -5]
  right_knee: {stance: {}}
  all_ankles: {}
gait: {}
controller: {type: qdmc, clearance: ~, prediction: {}}
