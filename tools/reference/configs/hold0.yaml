planner:
  start_hold: 0.0
