"""The world the LIDAR sees: static meshes from SUMO files plus this tick's vehicle boxes."""
