"""SUMO co-simulation: scenarios, the libsumo bridge, road geometry and the route frame."""
