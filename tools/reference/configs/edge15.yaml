planner:
  edge_clearance: 1.5
