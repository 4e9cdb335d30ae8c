sumo:
  extra_args:
  - --lanechange.duration
  - '3'
