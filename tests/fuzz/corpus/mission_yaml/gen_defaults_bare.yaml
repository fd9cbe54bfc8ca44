mission:
  box_min_m: [-14.5, -16.0, 0.0]
  box_max_m: [14.5, 16.0, 25.0]
  start_m: [0.0, -23.0, 0.0]
  time_limit_s: 1200.0
  max_views: 40
  cruise_speed_mps: 1.0
  hover_per_view_s: 0.0
  takeoff_altitude_m: 0.0
  return_guarantee: true
  time_cost: true
  stop_on_nonpositive_utility: false
  stop_when_explored: true
  reserve_s: 30.0
  lead_fraction: 0.2
  landing_tolerance_m: 1.0
  min_altitude_m: 2.0
  max_altitude_m: 120.0
  seed: 1
home:
  latitude_deg: 50.726
  longitude_deg: 7.0863
  altitude_amsl_m: 60.0
map:
  voxel_size_m: 0.5
  prob_hit: 0.7
  prob_miss: 0.4
  clamp_min: 0.12
  clamp_max: 0.97
  occupancy_threshold: 0.5
  max_views_per_voxel: 10
  sigma_max_sq_m2: 1e+07
  protect_surface: true
  grazing_angle_deg: 10.0
camera:
  fov_deg: 86.0
  model_image_size_px: 2040
  render_image_size_px: 256
  mount_pitch_deg: 45.0
  max_range_m: 20.0
  frame_rate_hz: 20.0
  sigma_img_px: 1.0
  depth_noise: false
  depth_noise_coeff_per_m: 0.001
gain:
  model: "expected_uncertainty"
  rays_per_axis: 64
  min_visibility: 0.05
  unknown_occupancy: 0.5
  frame_spacing_m: 1.0
  path_gain: "distinct_voxels"
  balance: "per_decision"
  worth_fraction: 0.0003
  gain_scale: 0.3
  proximity_max_distance_m: 2.0
cost:
  distance_weight_per_m: 1000.0
  turn_weight_per_rad: 30000.0
  obstacle_below_weight_min: 5000.0
  obstacle_below_weight_max: 6000.0
  start_distance_weight_min_per_m: 5000.0
  start_distance_weight_max_per_m: 12000.0
  altitude_weight_min_per_m: 300.0
  altitude_weight_max_per_m: 4000.0
  ramp_start_fraction: 0.8
  turn_includes_view_legs: true
  weight_ramp: "remaining_time"
hull:
  offset_m: 5.0
  alpha_m: 2.0
  refine_tolerance_m: 0.2
candidates:
  count: 100
  max_resample_rounds: 10
  clearance_m: 1.0
paths:
  planner: "rrt_connect"
  max_iterations: 2000
  time_cap_s: 1.0
  simplify: true
  check_step_m: 0.0
area:
  polygon_file: ""
  polygon_latlon: ""
  min_height_m: 0.0
  max_height_m: 30.0
