"""The LADFN planner: the paper's waypoint MDP, its PPO policy and the runtime unroll.

Importing it registers the MDP with gymnasium as ``ladfn-waypoint-v0`` (``import
ladfn_sumo.planning``, then ``gymnasium.make("ladfn-waypoint-v0")``), by entry-point string,
so highway-env and the environment module load only when the environment is made. It is
registered here, not on ``import ladfn_sumo``, so that the CLI's first lines — the signal
handlers among them — run before any heavy import."""


def register_envs() -> None:
    import gymnasium

    if "ladfn-waypoint-v0" not in gymnasium.registry:
        gymnasium.register(id="ladfn-waypoint-v0", entry_point="ladfn_sumo.planning.env:WaypointEnv")


register_envs()
