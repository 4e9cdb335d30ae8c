run:
  method: ladfn
  filter: false
  seed: 0
  yc_scale: null
  traffic_radius: 20.0
  timeout: null
  goal_margin: 40.0
sumo:
  step_length: 0.1
  max_insert_wait: 30.0
  warnings: false
  lane_change_duration: 0.0
  extra_args: []
world:
  seed: 0
  margin: 45.0
  grid: 0.5
  road_roughness: 0.01
  ground_roughness: 0.03
  ground_height: 0.08
  swell: 0.1
  sidewalk_width: 3.0
  curb_height: 0.15
  facade_detail: true
  tree_spacing: 7.0
  default_building_height: 12.0
  dressing: auto
  overlaps: clip
casting:
  engine: open3d
  threads: 0
lidar:
  channels: 16
  fov_down: -15.0
  fov_up: 15.0
  points_per_second: 300000
  rate: 10.0
  range: 45.0
  min_range: 1.0
  noise_std: 0.02
  dropout: 0.0
  random_phase: true
  rolling_shutter: true
  mount_height: 1.8
  mount_forward: 0.0
body:
  enabled: true
  pitch_gradient: 1.5
  roll_gradient: 4.0
  heave_frequency: 1.2
  pitch_frequency: 1.3
  roll_frequency: 1.6
  damping: 0.3
  roughness: A
  wheelbase: 2.7
  track: 1.6
imu:
  enabled: true
  rate: 200.0
  preroll: 1.0
  lever_arm:
  - 0.0
  - 0.0
  - -1.3
  gyro_noise_density: 0.005
  gyro_turn_on_bias: 0.5
  gyro_bias_instability: 3.0
  gyro_scale_error: 0.01
  accel_noise_density: 7.0e-05
  accel_turn_on_bias: 0.01
  accel_bias_instability: 5.0e-05
  accel_scale_error: 0.01
wheels:
  enabled: true
  rate: 50.0
  teeth: 48
  radius: 0.31
  radius_error: 0.005
  wheel_radius_error: 0.001
  tooth_error: 0.002
  timer: 1.0e-06
  floor: 0.3
  slip_stiffness: 15.0
  rear_brake_share: 0.3
  rear_load_share: 0.4
  track: 1.6
odometry:
  backend: loam
  threads: 0
  kiss:
    voxel_size: 0.5
    max_points_per_voxel: 20
    deskew: true
    initial_threshold: 2.0
    min_motion_th: 0.1
    max_num_iterations: 500
    convergence_criterion: 0.0001
    max_num_threads: 1
    sparse: false
  loam:
    edge_voxel: 0.3
    plane_voxel: 0.5
    ground_voxel: 0.5
    map_voxel: 0.25
    map_radius: 50.0
    geometry_radius: 1.0
    geometry_neighbours: 20
    geometry_every: 5
    line_dominance: 3.0
    plane_spread: 0.05
    ground_spread: 0.2
    max_correspondence: 1.0
    kernel: 0.2
    kernel_start: 2.0
    retry_inliers: 0.9
    pairings: 6
    steps: 4
    converged: 0.0001
    repair: 0.01
    motion_window: 3
    ground_vertical: true
    deskew: rounds
    deskew_rounds: 3
    imu: full
    bias_gain: 0.02
    tilt_window: 2.0
    degenerate_floor: 0.0
  judges: []
planner:
  model: null
  variant: vehicle
  policy: ppo
  horizon: 10
  replan_every: 1.0
  slots: 2
  step_duration: 0.4
  cruise_speed: 8.0
  smoothing: 10.0
  max_lateral_slope: 0.2
  edge_clearance: 0.5
  edge_clearance_growth: 0.0
  stop_steps: 4
  start_hold: 4.0
  junction_hold: 30.0
stanley:
  gain: 1.0
  softening: 1.0
  max_steer: 0.5
  max_steer_rate: 0.35
  wheelbase: 2.7
  search: 10.0
speed:
  gain: 1.0
  max_accel: 2.5
  max_decel: 5.0
