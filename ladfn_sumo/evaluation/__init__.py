"""Metrics, trajectories and plots."""
