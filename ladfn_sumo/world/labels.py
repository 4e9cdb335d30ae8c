"""Semantic labels carried by every triangle and every LIDAR point (stable integers)."""

from enum import IntEnum


class Label(IntEnum):
    NONE = 0  # no hit / unknown
    GROUND = 1  # terrain beside the road
    ROAD = 2  # drivable surface (lanes, junctions)
    SIDEWALK = 3  # sidewalks and curbs
    BUILDING = 4
    VEGETATION = 5  # trunks and crowns
    POLE = 6  # poles, lamps, signs
    VEHICLE = 7  # every SUMO vehicle, the ego included


# Labels whose points LOAM finds structure in: the paper's "feature-rich" regions.
STRUCTURE_LABELS = (Label.BUILDING, Label.VEGETATION, Label.POLE)
