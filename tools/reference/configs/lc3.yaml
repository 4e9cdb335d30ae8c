sumo:
  lane_change_duration: 3
