odometry:
  loam:
    degenerate_floor: 30
