"""Low-level control: an arc-length cubic spline, Stanley steering, speed control and the
kinematic bicycle that moves the ego."""
