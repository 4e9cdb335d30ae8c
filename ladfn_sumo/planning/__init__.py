"""The LADFN planner: the paper's waypoint MDP, its PPO policy and the runtime unroll."""
