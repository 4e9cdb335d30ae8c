"""LIDAR odometry: one interface (``register(points, times) -> 4x4``), two backends,
LOAM edge features (``y_c``) and the paper's "+F" vehicle filter."""
