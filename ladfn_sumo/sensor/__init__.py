"""The LIDAR sensor model."""
