planner:
  edge_clearance_growth: 0.0035
