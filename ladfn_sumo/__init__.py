"""ladfn_sumo: LADFN (Learning Actions for Drift-Free Navigation) on SUMO, a ray-cast
LIDAR and LIDAR odometry, CPU only.

The package is laid out by the stages of the loop (README, Layout): ``simulation``
(SUMO), ``world`` (static meshes + vehicle boxes), ``sensor`` (LIDAR), ``cosim`` (the
three, a tick at a time), ``odometry``, ``planning`` (the LADFN MDP and PPO planner),
``control`` (spline, Stanley, bicycle), ``loop`` (the tick's stages, the judge, the
recorder), ``scenes`` (authoring scenes by written rules), ``experiments`` (sweeps,
benchmarks, calibration, reports) and ``run`` (the closed loop's CLI).
"""

__version__ = "0.1.0"

